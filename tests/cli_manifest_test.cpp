// Every finished run is verifiable: its manifest (the size and SHA-256 of each file it wrote),
// checked by --tabulate and --resume, which names a damaged run with the file that does not
// match and redoes it after moving it aside.
#include <alm/experiment/manifest.hpp>
#include <alm/experiment/run.hpp>
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <chrono>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_fixture.hpp"

namespace {

std::string read(const std::string& path) { return alm::io::read_file(path); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// FIPS 180-4's examples, and one long enough to span the reader's 1 MiB blocks.
TEST_F(Cli, Sha256OfAFileIsTheStandardsOwn) {
  write("abc", "abc");
  write("empty", "");
  write("two-blocks", "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq");
  write("million", std::string(1000000, 'a'));
  write("long", std::string(3 << 20, 'x'));
  EXPECT_EQ(alm::experiment::sha256_file(file("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(alm::experiment::sha256_file(file("empty")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(alm::experiment::sha256_file(file("two-blocks")), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(alm::experiment::sha256_file(file("million")), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const auto r = run_raw("sha256sum " + file("long"));  // coreutils' own, on 3 MiB
  EXPECT_EQ(r.out.substr(0, 64), alm::experiment::sha256_file(file("long")));
  EXPECT_THROW(alm::experiment::sha256_file(file("none")), std::runtime_error);
}

class Manifest : public Cli {
 protected:
  std::string sweep_file() const {
    // every run's steps kept (keep_steps), so that each can be damaged and compared whole
    write("s.toml", "seeds = 3\nkeep_steps = \"all\"\n[[group]]\nname = \"a\"\nconfig = \"" + std::string(ALM_SOURCE_DIR) + "/configs/particle.toml\"\n");
    return file("s.toml");
  }
  Result sweep(const std::string& out, const std::string& how = "") const {
    return run("sweep " + sweep_file() + (how == " --tabulate" ? "" : " --jobs 2") + " --out " + file(out) + how);
  }
};

TEST_F(Manifest, AFinishedRunListsEveryFileItWroteWithItsSizeAndChecksum) {
  ASSERT_EQ(sweep("s").code, 0);
  const std::string dir = file("s/a/seed1");
  const auto m = nlohmann::json::parse(read(dir + "/manifest.json"));
  EXPECT_EQ(m["format"], "alm-run-manifest");
  EXPECT_EQ(m["version"], 1);
  std::vector<std::string> names;
  for (const auto& [name, f] : m["files"].items()) {
    names.push_back(name);
    EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), fs::file_size(dir + "/" + name)) << name;
    EXPECT_EQ(f["sha256"].get<std::string>(), run_raw("sha256sum " + dir + "/" + name).out.substr(0, 64)) << name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"config.toml", "model.alm", "steps.csv", "summary.json", "trials.csv"}));
  EXPECT_EQ(alm::experiment::check_run(dir).state, alm::experiment::RunCheck::verified);
  // what the viewer adds later (a screenshot, a saved model) is no damage
  write("s/a/seed1/screenshot-1.png", "png");
  EXPECT_EQ(alm::experiment::check_run(dir).state, alm::experiment::RunCheck::verified);
}

TEST_F(Manifest, ADamagedRunIsNamedWithItsFileThenMovedAsideAndRedoneToTheSameTable) {
  ASSERT_EQ(sweep("clean").code, 0);
  ASSERT_EQ(sweep("hurt").code, 0);
  const std::string truncated = read(file("hurt/a/seed1/summary.json")).substr(0, 20);
  alm::io::write_atomically(file("hurt/a/seed1/summary.json"), truncated);
  std::string edited = read(file("hurt/a/seed2/summary.json"));  // a number changed by hand, the size kept
  const auto at = edited.find("\"samples_total\": ") + 17;
  edited[at] = edited[at] == '9' ? '8' : static_cast<char>(edited[at] + 1);
  alm::io::write_atomically(file("hurt/a/seed2/summary.json"), edited);
  fs::remove(file("hurt/a/seed3/trials.csv"));

  auto r = sweep("hurt", " --tabulate");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "0 finished runs verified against their manifests, 3 damaged")) << r.err;
  EXPECT_TRUE(has(r.err, "hurt/a/seed1: summary.json: 20 bytes where the manifest says")) << r.err;
  EXPECT_TRUE(has(r.err, "hurt/a/seed2: summary.json: changed (its SHA-256 is not the manifest's)")) << r.err;
  EXPECT_TRUE(has(r.err, "hurt/a/seed3: trials.csv: missing")) << r.err;
  EXPECT_EQ(read(file("hurt/a/seed1/summary.json")), truncated);  // tabulating touches nothing

  r = sweep("hurt", " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"seed1", "seed2", "seed3"})
    EXPECT_TRUE(has(r.err, "sweep: damaged: " + file("hurt/a/") + s + ": ")) << r.err;
  EXPECT_TRUE(has(r.err, "resuming " + file("hurt") + ": 0 of 3 runs finished (left as they are), 3 to run")) << r.err;
  // moved aside as they were, never deleted, logs too
  EXPECT_EQ(read(file("hurt/damaged/a/seed1/summary.json")), truncated);
  EXPECT_EQ(read(file("hurt/damaged/a/seed2/summary.json")), edited);
  EXPECT_TRUE(fs::exists(file("hurt/damaged/a/seed1.log")));
  EXPECT_FALSE(fs::exists(file("hurt/damaged/a/seed3/trials.csv")));
  EXPECT_TRUE(fs::exists(file("hurt/damaged/a/seed3/steps.csv")));
  EXPECT_EQ(untimed_table(file("hurt/table.csv")), untimed_table(file("clean/table.csv")));
  for (const char* s : {"seed1", "seed2", "seed3"}) {
    EXPECT_EQ(read(file(std::string("hurt/a/") + s + "/steps.csv")), read(file(std::string("clean/a/") + s + "/steps.csv"))) << s;
    EXPECT_EQ(alm::experiment::check_run(file(std::string("hurt/a/") + s)).state, alm::experiment::RunCheck::verified) << s;
  }

  // once more: nothing to redo; a second damage of the same run goes beside the first
  r = sweep("hurt", " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "3 finished runs verified against their manifests")) << r.err;
  EXPECT_TRUE(has(r.err, "3 of 3 runs finished (left as they are), 0 to run")) << r.err;
  std::ofstream(file("hurt/a/seed1/steps.csv"), std::ios::app) << "1,2,3\n";
  fs::remove(file("hurt/a/seed2/summary.json"));  // a finished run that lost its summary is damaged, not unstarted
  r = sweep("hurt", " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "seed1: steps.csv: ")) << r.err;
  EXPECT_TRUE(has(r.err, "seed2: summary.json: missing; moved to")) << r.err;
  EXPECT_TRUE(fs::exists(file("hurt/damaged/a/seed1-2/steps.csv")));
  EXPECT_TRUE(fs::exists(file("hurt/damaged/a/seed2-2/steps.csv")));
  EXPECT_EQ(untimed_table(file("hurt/table.csv")), untimed_table(file("clean/table.csv")));
}

TEST_F(Manifest, ARunWithoutOneIsTabulatedButSaidToBeUnverifiedAndABrokenSummaryIsNamed) {
  ASSERT_EQ(sweep("old").code, 0);
  fs::remove(file("old/a/seed1/manifest.json"));  // as a run made before manifests
  auto r = sweep("old", " --tabulate");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "2 finished runs verified against their manifests, 1 without one (made before manifests: not verifiable)")) << r.err;
  alm::io::write_atomically(file("old/a/seed1/summary.json"), "{\"task\": ");
  r = sweep("old", " --tabulate");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "old/a/seed1: summary.json: not readable JSON (")) << r.err;
  // a manifest that is not one is damage too, named as such
  alm::io::write_atomically(file("old/a/seed2/manifest.json"), "[1, 2");
  EXPECT_TRUE(has(alm::experiment::check_run(file("old/a/seed2")).what(file("old/a/seed2")), "manifest.json: not readable JSON"));
  alm::io::write_atomically(file("old/a/seed2/manifest.json"), "{\"format\": \"alm-run-manifest\", \"version\": 9, \"files\": {}}");
  EXPECT_TRUE(has(alm::experiment::check_run(file("old/a/seed2")).what(file("old/a/seed2")), "manifest.json: version 9, and this ALM reads version 1"));
}

// A run directory's clearing cut short at any moment (the sweep killed while its --resume clears a
// run to redo it) still leaves a run directory, which the next clearing empties: never a remnant
// without config.toml and INCOMPLETE that no sweep would touch again.
TEST_F(Cli, AClearingCutShortAtAnyMomentLeavesARunDirectoryTheNextOneEmpties) {
  const std::string dir = file("out/arm/seed1");
  auto fill = [&] {  // what a run writes first, then a run's worth of files (the viewer's saved models)
    fs::create_directories(dir);
    write("out/arm/seed1/INCOMPLETE", "");
    write("out/arm/seed1/config.toml", "max_trials = 1\n");
    for (const char* f : {"steps.csv", "trials.csv", "summary.json", "manifest.json"}) write(std::string("out/arm/seed1/") + f, "x");
    for (int k = 0; k < 3000; ++k) std::ofstream(dir + "/model-" + std::to_string(k) + ".alm") << "x";
  };
  fill();
  const auto t0 = std::chrono::steady_clock::now();
  alm::experiment::clear_run_directory(dir);
  const double whole = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(fs::is_empty(dir));
  int cut = 0;
  for (int k = 1; k <= 24; ++k) {
    fill();
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      char c = 1;
      if (::write(ready[1], &c, 1) != 1) ::_exit(2);
      alm::experiment::clear_run_directory(dir);
      ::_exit(0);
    }
    char c;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);
    std::this_thread::sleep_for(std::chrono::duration<double>(whole * k / 25.0));  // spread over a clearing
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ::close(ready[0]);
    ::close(ready[1]);
    const bool killed = WIFSIGNALED(status);
    if (killed && !fs::is_empty(dir)) ++cut;
    EXPECT_TRUE(alm::experiment::is_run_directory(dir)) << "cut " << k << "/25 of the way: " << std::distance(fs::directory_iterator(dir), fs::directory_iterator()) << " files left";
    EXPECT_NO_THROW(alm::experiment::clear_run_directory(dir)) << k;
    EXPECT_TRUE(fs::is_empty(dir)) << k;
  }
  EXPECT_GE(cut, 3) << "too few clearings were cut in the middle to say anything (" << whole << " s a clearing)";
}

// A full disk fails every run after the first that meets it: the sweep starts no more, says so
// with the run and the system's words, and --resume finishes it once there is room. (A small
// tmpfs as the disk: root only.)
TEST_F(Cli, AFullDiskStopsTheSweepWhichResumesOnceThereIsRoom) {
  const std::string out = file("small");
  fs::create_directories(out);
  if (::geteuid() != 0 || std::system(("mount -t tmpfs -o size=256k tmpfs " + out + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root)";
  struct Unmount {
    std::string dir;
    ~Unmount() {
      if (std::system(("umount -l " + dir).c_str()) != 0) std::fprintf(stderr, "could not unmount %s\n", dir.c_str());
    }
  } unmount{out};
  write("s.toml", "seeds = 4\n[[group]]\nname = \"a\"\nconfig = \"" + std::string(ALM_SOURCE_DIR) + "/configs/particle.toml\"\n");
  auto r = run("sweep " + file("s.toml") + " --jobs 1 --out " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "error: " + out + ": the disk is full (a seed1: ")) << r.err;
  EXPECT_TRUE(has(r.err, "No space left on device")) << r.err;
  EXPECT_TRUE(has(r.err, "0 of 4 runs finished; make room on its file system, then --resume")) << r.err;
  for (const char* later : {"seed2", "seed3", "seed4"}) EXPECT_FALSE(fs::exists(out + "/a/" + later + ".log")) << later << " was started";
  ASSERT_EQ(std::system(("mount -o remount,size=64m " + out).c_str()), 0);  // room made
  r = run("sweep " + file("s.toml") + " --jobs 1 --out " + out + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "0 of 4 runs finished (left as they are), 4 to run")) << r.err;
  EXPECT_TRUE(has(r.err, "table: " + out + "/table.md (4 of 4 runs complete)")) << r.err;
}

// While a sweep works in a directory, a second one there is refused before it does anything; a
// sweep killed outright leaves no run going (each dies with it) and is resumed.
TEST_F(Cli, OneSweepAtATimeInADirectoryAndNoRunOutlivesItsSweep) {
  write("long.toml", "seeds = 2\n[[group]]\nname = \"arm\"\nconfig = \"" + std::string(ALM_SOURCE_DIR) +
                         "/configs/arm2.toml\"\nset = [\"max_trials=200\", \"arm.nmse_threshold=1e-12\"]\n");
  const std::string sweep = std::string(ALM_BINARY) + " sweep " + file("long.toml") + " --jobs 2 --out " + file("out");
  // the first sweep, killed with SIGKILL once its runs have written steps; meanwhile a second one
  const auto r = run_raw("sh -c '" + sweep + " 2>/dev/null & pid=$!; n=0; until [ -s " + file("out/arm/seed1/steps.csv") +
                         " ]; do sleep 0.05; n=$((n+1)); [ $n -gt 2400 ] && break; done; " + sweep + " --resume; echo second=$?; kill -KILL $pid; sleep 0.5; "
                         "pgrep -f \"^" + std::string(ALM_BINARY) + " sweep " + file("long.toml") + "\" | wc -l'");
  EXPECT_TRUE(has(r.err, "another alm sweep (process ")) << r.err;
  EXPECT_TRUE(has(r.err, "is working in this directory: nothing was done")) << r.err;
  EXPECT_TRUE(has(r.out, "second=1")) << r.out;
  EXPECT_TRUE(has(r.out, "\n0\n")) << r.out;  // no run (nor sweep) left going
  for (const char* s : {"seed1", "seed2"}) EXPECT_TRUE(fs::exists(file(std::string("out/arm/") + s + "/INCOMPLETE"))) << s;
  // and the lock went with them: a resume may start (stopped at once: its runs are long)
  const auto again = run("sweep " + file("long.toml") + " --out " + file("out") + " --tabulate");
  EXPECT_FALSE(has(again.err, "another alm sweep")) << again.err;
  EXPECT_TRUE(has(again.err, "0 of 2 runs finished")) << again.err;
}

}  // namespace
