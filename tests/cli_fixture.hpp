// The command line under test: the `alm` binary run in a temporary directory, its exit code,
// output and errors; helpers to signal it mid-run and to make the cross benchmark's data.
#pragma once

#include <alm/io/atomic_file.hpp>
#include <gtest/gtest.h>
#include "temp_dir.hpp"
#include <nlohmann/json.hpp>
#include <array>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <csignal>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

namespace {

namespace fs = std::filesystem;

// A sweep table's text (table.md or table.csv, read from `path`) without its wall-clock rows, which
// differ from run to run.
inline std::string untimed_table(const std::string& path) {
  std::istringstream in(alm::io::read_file(path));
  std::string kept;
  for (std::string line; std::getline(in, line);)
    if (line.find("wall_seconds") == std::string::npos && line.find("x_realtime") == std::string::npos) kept += line + "\n";
  return kept;
}

struct Result {
  int code;
  std::string out, err;
};

class Cli : public alm::test::TempDirTest {
 protected:

  Result run(const std::string& args) const { return run_raw(std::string(ALM_BINARY) + " " + args); }

  Result run_raw(const std::string& command) const {
    const std::string err = file("stderr.txt");
    const std::string cmd = command + " 2>" + err;
    Result r{};
    FILE* p = ::popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = fs::exists(err) ? alm::io::read_file(err) : "";
    return r;
  }

  void write(const std::string& name, const std::string& text) const { alm::io::write_atomically(file(name), text); }

  // Runs `command` in the background and sends it `signal` once `path` holds more than `lines`
  // lines (and `extra` seconds later), however slow the machine (sanitizers, a loaded CI host):
  // a fixed timeout used to fire before a slow start had written anything. At most 120 s.
  Result signal_when(const std::string& command, const std::string& signal, const std::string& path, long lines, double extra = 0.0) const {
    const std::string wait = "n=0; until [ -f '" + path + "' ] && [ \"$(wc -l < '" + path + "')\" -gt " + std::to_string(lines) +
                             " ]; do sleep 0.05; n=$((n+1)); [ $n -gt 2400 ] && break; done";
    return run_raw("sh -c '" + escaped(command) + " & pid=$!; " + escaped(wait) + "; sleep " + std::to_string(extra) + "; kill -" + signal +
                   " $pid; wait $pid'");
  }
  static std::string escaped(const std::string& s) {  // for a single-quoted sh -c argument
    std::string out;
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out;
  }

  void make_cross() const {
    ASSERT_EQ(run("lwpr stream cross --rows 3000 --seed 2 --out " + file("train.csv")).code, 0);
    ASSERT_EQ(run("lwpr stream cross --test --out " + file("test.csv")).code, 0);
  }
};

}  // namespace
