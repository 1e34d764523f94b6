// Experiments under test: a temporary directory for configurations and run directories, and the
// message of a configuration error.
#pragma once

#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/experiment/sweep.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/learn/learner.hpp>
#include <gtest/gtest.h>
#include "temp_dir.hpp"
#include "test_support.hpp"
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace alm::experiment;
namespace fs = std::filesystem;

const std::string kConfigs = std::string(ALM_SOURCE_DIR) + "/configs";

class Experiment : public alm::test::TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    alm::io::write_atomically(path(name), text);
    return path(name);
  }
};

inline std::string config_error(const std::function<void()>& f) { return alm::test::error_of<ConfigError>(f); }  // (inline: not every test uses it)

}  // namespace
