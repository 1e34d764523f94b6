#include "alm/experiment/manifest.hpp"

#include "alm/experiment/run.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/learn/learner.hpp>

#include <nlohmann/json.hpp>

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace alm::experiment {

namespace fs = std::filesystem;

std::string sha256_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (missing or unreadable)");
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error(path + ": SHA-256 is not available");
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), md.data(), &n);
  std::string hex;
  char b[3];
  for (unsigned int i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", md[i]);
    hex += b;
  }
  return hex;
}

namespace {

// The run's own records: what the manifest lists.
bool recorded(const std::string& name) {
  static const char* exact[] = {"config.toml", "steps.csv", "trials.csv", "summary.json", "slurm.json", "family_tracking.csv", "family_choices.csv", "visited.csv", "visited.csv.gz", "trusted.csv.gz", "learning.csv.gz"};
  for (const char* e : exact)
    if (name == e) return true;
  for (const auto& ext : learn::model_extensions())
    if (name == "model." + ext) return true;
  return false;
}

}  // namespace

void write_manifest(const std::string& run_dir, const std::vector<std::string>& leave_out) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(run_dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && recorded(name) && std::find(leave_out.begin(), leave_out.end(), name) == leave_out.end()) names.push_back(name);
  }
  std::sort(names.begin(), names.end());  // the same files give the same manifest
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  for (const auto& n : names) {
    const std::string path = (fs::path(run_dir) / n).string();
    files[n] = {{"bytes", fs::file_size(path)}, {"sha256", sha256_file(path)}};
  }
  nlohmann::ordered_json m;
  m["format"] = "alm-run-manifest";
  m["version"] = 1;
  m["algorithm"] = "sha256";
  m["files"] = files;
  io::write_atomically((fs::path(run_dir) / kManifest).string(), m.dump(2) + "\n");
}

std::string RunCheck::what(const std::string& run_dir) const {
  std::string s = run_dir + ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) s += (i ? "; " : "") + problems[i];
  return s;
}

RunCheck check_run(const std::string& run_dir) {
  RunCheck c;
  const fs::path dir(run_dir), mpath = dir / kManifest;
  std::error_code ec;
  if (!fs::exists(mpath, ec)) return c;  // no_manifest
  c.state = RunCheck::damaged;
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(io::read_file(mpath.string()));
  } catch (const std::exception& e) {
    c.problems.push_back(std::string(kManifest) + ": not readable JSON (" + e.what() + ")");
    return c;
  }
  if (!m.is_object() || m.value("format", std::string()) != "alm-run-manifest" || !m.contains("files") || !m["files"].is_object()) {
    c.problems.push_back(std::string(kManifest) + ": not an ALM run manifest");
    return c;
  }
  if (!m["version"].is_number_integer() || m["version"].get<int>() != 1) {
    c.problems.push_back(std::string(kManifest) + ": version " + m["version"].dump() + ", and this ALM reads version 1");
    return c;
  }
  const auto& files = m["files"];
  if (!files.contains("summary.json")) c.problems.push_back(std::string(kManifest) + ": lists no summary.json");
  // sizes first: a truncated or grown file is found without reading anything
  std::vector<std::string> to_hash;
  for (const auto& [name, f] : files.items()) {
    if (name.empty() || name.find('/') != std::string::npos || !f.is_object() || !f.contains("bytes") || !f["bytes"].is_number_unsigned() ||
        !f.contains("sha256") || !f["sha256"].is_string()) {
      c.problems.push_back(std::string(kManifest) + ": the entry '" + name + "' is not {bytes, sha256}");
      continue;
    }
    const fs::path p = dir / name;
    if (!fs::is_regular_file(p, ec)) {
      c.problems.push_back(name + ": missing");
      continue;
    }
    const auto have = fs::file_size(p, ec), want = f["bytes"].get<std::uintmax_t>();
    if (ec || have != want) {
      c.problems.push_back(name + ": " + std::to_string(have) + " bytes where the manifest says " + std::to_string(want));
      continue;
    }
    to_hash.push_back(name);
  }
  for (const auto& name : to_hash) {
    try {
      if (sha256_file((dir / name).string()) != files[name]["sha256"].get<std::string>())
        c.problems.push_back(name + ": changed (its SHA-256 is not the manifest's)");
    } catch (const std::exception& e) {
      c.problems.push_back(name + ": " + e.what());
    }
  }
  if (c.problems.empty()) c.state = RunCheck::verified;
  return c;
}

std::string move_aside(const std::string& run_dir, const std::string& damaged_root, const std::string& name) {
  fs::create_directories(damaged_root);
  std::string to = (fs::path(damaged_root) / name).string();
  for (int k = 2; fs::exists(to); ++k) to = (fs::path(damaged_root) / (name + "-" + std::to_string(k))).string();
  fs::create_directories(fs::path(to).parent_path());
  fs::rename(run_dir, to);  // the same file system: the sweep's own directory
  return to;
}

}  // namespace alm::experiment
