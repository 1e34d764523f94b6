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
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <zlib.h>

namespace alm::io {

/// Whether `bytes` begin as a gzip stream does (its magic, 1f 8b, and deflate, 08).
inline bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0x1f && static_cast<unsigned char>(bytes[1]) == 0x8b &&
         static_cast<unsigned char>(bytes[2]) == 0x08;
}

/// `text` as one gzip stream at `level` (1 fastest .. 9 smallest).
inline std::string gzip(std::string_view text, int level = 1) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("gzip: cannot start zlib's deflate");
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  std::size_t in_left = text.size();
  int rc = Z_OK;
  while (rc == Z_OK && z.total_out < out.size()) {  // in steps that fit zlib's 32-bit counts
    if (z.avail_in == 0 && in_left > 0) {
      const uInt take = static_cast<uInt>(std::min<std::size_t>(in_left, 1u << 30));
      z.avail_in = take;
      in_left -= take;
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
    z.avail_out = static_cast<uInt>(std::min<std::size_t>(out.size() - z.total_out, 1u << 30));
    rc = deflate(&z, in_left == 0 ? Z_FINISH : Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR) rc = Z_OK;  // no progress possible this round: more input or room next
  }
  const std::size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: zlib's deflate failed");
  out.resize(n);
  return out;
}

/// The text of the gzip stream `bytes` (read from `path`, named in errors): a stream cut short,
/// damaged (its CRC-32 or length not the text's) or followed by anything is an error.
inline std::string gunzip(std::string_view bytes, const std::string& path) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw std::runtime_error(path + ": cannot start zlib's inflate");
  std::string out;
  out.resize(std::max<std::size_t>(bytes.size() * 4, 4096));
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  std::size_t in_left = bytes.size();
  int rc = Z_OK;
  while (rc == Z_OK) {
    if (z.avail_in == 0 && in_left > 0) {
      const uInt take = static_cast<uInt>(std::min<std::size_t>(in_left, 1u << 30));
      z.avail_in = take;
      in_left -= take;
    }
    if (z.total_out == out.size()) {
      if (out.size() >= (std::size_t{1} << 36)) {
        inflateEnd(&z);
        throw std::runtime_error(path + ": a gzip stream of more than 64 GiB of text: not a model ALM wrote");
      }
      out.resize(out.size() * 2);
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
    z.avail_out = static_cast<uInt>(std::min<std::size_t>(out.size() - z.total_out, 1u << 30));
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR && (z.avail_in > 0 || in_left > 0)) rc = Z_OK;  // out of room: grown above
  }
  const std::size_t n = z.total_out, used = bytes.size() - in_left - z.avail_in;
  const std::string why = rc == Z_STREAM_END ? "" : rc == Z_BUF_ERROR ? "cut short" : (z.msg ? z.msg : "not a gzip stream");
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error(path + ": a gzip stream that is " + (rc == Z_BUF_ERROR ? why : "damaged (" + why + ")"));
  if (used != bytes.size())
    throw std::runtime_error(path + ": " + std::to_string(bytes.size() - used) + " bytes after the end of its gzip stream");
  out.resize(n);
  return out;
}

/// The text of the file at `path`: inflated if it is gzip, as it is otherwise. Throws
/// std::runtime_error naming the file.
inline std::string read_text(const std::string& path) {
  std::string bytes = read_file(path);
  if (!is_gzip(bytes)) return bytes;
  return gunzip(bytes, path);
}

/// Replaces the file at `path` by its gzip (atomically), unless it is one already.
inline void compress_file(const std::string& path, int level = 1) {
  const std::string bytes = read_file(path);
  if (is_gzip(bytes)) return;
  write_atomically(path, gzip(bytes, level));
}

}  // namespace alm::io
