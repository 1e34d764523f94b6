// alm/io/gzip.hpp — model files stored gzip-compressed (RFC 1952) and read either way.
//
// A run's model file (model.alm, model.xml, model.ssgp) is text made of shortest round-trip
// decimals, about 3x its size in gzip at the fastest level; output.compress_model (on by default)
// stores it so. Every reader of a model file goes through read_text(), which inflates a gzip file
// and passes any other file through, so files written either way, before or since, load alike.
// The compressed bytes are the same for the same text (no time or name in the header: zlib's
// default header has neither), so a run repeated gives the same file, byte for byte.
//
// Users of this header link ZLIB::ZLIB.
#pragma once

#include <alm/io/atomic_file.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <sys/mman.h>
#include <zlib.h>

namespace alm::io {

/// Whether `bytes` begin as a gzip stream does (its magic, 1f 8b, and deflate, 08).
inline bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0x1f && static_cast<unsigned char>(bytes[1]) == 0x8b &&
         static_cast<unsigned char>(bytes[2]) == 0x08;
}

namespace detail {

// `text` as one gzip member at `level`.
inline std::string gzip_member(std::string_view text, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("gzip: cannot start zlib's deflate");
  // room for the worst case, never written over but where deflate writes (pages untouched are
  // never faulted in: on a virtual machine each fault costs microseconds)
  const std::size_t room = deflateBound(&z, static_cast<uLong>(text.size())) + 64;
  std::unique_ptr<char[]> out(new char[room]);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  std::size_t in_left = text.size();
  int rc = Z_OK;
  while (rc == Z_OK && z.total_out < room) {  // in steps that fit zlib's 32-bit counts
    if (z.avail_in == 0 && in_left > 0) {
      const uInt take = static_cast<uInt>(std::min<std::size_t>(in_left, 1u << 30));
      z.avail_in = take;
      in_left -= take;
    }
    z.next_out = reinterpret_cast<Bytef*>(out.get() + z.total_out);
    z.avail_out = static_cast<uInt>(std::min<std::size_t>(room - z.total_out, 1u << 30));
    rc = deflate(&z, in_left == 0 ? Z_FINISH : Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR) rc = Z_OK;  // no progress possible this round: more input or room next
  }
  const std::size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: zlib's deflate failed");
  return std::string(out.get(), n);
}

// Inflates the gzip member that starts at bytes[at] onto the end of `out`; returns where it ends.
inline std::size_t gunzip_member(std::string_view bytes, std::size_t at, std::string& out, const std::string& path) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw std::runtime_error(path + ": cannot start zlib's inflate");
  const std::size_t base = out.size();
  if (out.capacity() < base + 4 * (bytes.size() - at)) out.reserve(base + 4 * (bytes.size() - at));
  out.resize(std::max(out.capacity(), base + 4096));
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + at));
  std::size_t in_left = bytes.size() - at;
  int rc = Z_OK;
  while (rc == Z_OK) {
    if (z.avail_in == 0 && in_left > 0) {
      const uInt take = static_cast<uInt>(std::min<std::size_t>(in_left, 1u << 30));
      z.avail_in = take;
      in_left -= take;
    }
    if (base + z.total_out == out.size()) {
      if (out.size() >= (std::size_t{1} << 36)) {
        inflateEnd(&z);
        throw std::runtime_error(path + ": a gzip stream of more than 64 GiB of text: not a model ALM wrote");
      }
      out.resize(out.size() * 2);
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + base + z.total_out);
    z.avail_out = static_cast<uInt>(std::min<std::size_t>(out.size() - base - z.total_out, 1u << 30));
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR && (z.avail_in > 0 || in_left > 0)) rc = Z_OK;  // out of room: grown above
  }
  const std::size_t end = bytes.size() - in_left - z.avail_in;
  out.resize(base + z.total_out);
  const std::string why = rc == Z_STREAM_END ? "" : rc == Z_BUF_ERROR ? "cut short" : (z.msg ? z.msg : "not a gzip stream");
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error(path + ": a gzip stream that is " + (rc == Z_BUF_ERROR ? why : "damaged (" + why + ")"));
  return end;
}

}  // namespace detail

/// `text` as a gzip stream at `level` (1 fastest .. 9 smallest): members of 1 MiB of text each
/// (RFC 1952 allows any number; gzip, zcat, Python's gzip read them as one), compressed on up to
/// four threads. The bytes depend on the text and the level alone, never on the threads.
inline std::string gzip(std::string_view text, int level = 1) {
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  const std::size_t chunks = std::max<std::size_t>(1, (text.size() + kChunk - 1) / kChunk);
  if (chunks == 1) return detail::gzip_member(text, level);
  std::vector<std::string> parts(chunks);
  std::vector<std::exception_ptr> errors(chunks);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < chunks;) {
      try {
        parts[k] = detail::gzip_member(text.substr(k * kChunk, kChunk), level);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>({chunks, 4, std::max(1u, std::thread::hardware_concurrency())});
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  std::size_t n = 0;
  for (const auto& p : parts) n += p.size();
  std::string out;
  out.reserve(n);
  for (const auto& p : parts) out += p;
  return out;
}

/// The text of the gzip stream `bytes` (read from `path`, named in errors), every member of it:
/// a stream cut short, damaged (a member's CRC-32 or length not its text's) or followed by
/// anything that is not another member is an error.
inline std::string gunzip(std::string_view bytes, const std::string& path) {
  std::string out;
  std::size_t at = 0;
  do {
    at = detail::gunzip_member(bytes, at, out, path);
  } while (at < bytes.size() && is_gzip(bytes.substr(at)));
  if (at != bytes.size()) throw std::runtime_error(path + ": " + std::to_string(bytes.size() - at) + " bytes after the end of its gzip stream");
  return out;
}

/// The text of the file at `path`: inflated if it is gzip, as it is otherwise. Throws
/// std::runtime_error naming the file.
inline std::string read_text(const std::string& path) {
  std::string bytes = read_file(path);
  if (!is_gzip(bytes)) return bytes;
  return gunzip(bytes, path);
}

/// Replaces the file at `path` by its gzip (atomically), unless it is one already. The file is
/// read through a mapping of the page cache (no copy of a model of tens of megabytes).
inline void compress_file(const std::string& path, int level = 1) {
  detail::check_path(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) detail::fail(path, "cannot open", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    detail::fail(path, "not a regular file: not compressed");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  void* map = size > 0 ? ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0) : nullptr;
  ::close(fd);
  if (map == MAP_FAILED) detail::fail(path, "cannot map", errno);
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() {
      if (p) ::munmap(p, n);
    }
  } unmap{map, size};
  const std::string_view bytes(static_cast<const char*>(map), size);
  if (is_gzip(bytes)) return;
  write_atomically(path, gzip(bytes, level));
}

}  // namespace alm::io
