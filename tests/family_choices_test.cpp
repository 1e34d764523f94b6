// family_choices.csv, the record of an adaptive curriculum's choices: what the run's writer
// writes, and its one reader's refusals (the reader of replays and of alm.load_run). That a run's
// record reads back to the choices it made: family_test.cpp (EveryAdaptiveChoiceIsRecorded...).
#include <alm/experiment/family_choices.hpp>
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace {

using alm::experiment::FamilyChoice;
namespace family_choices = alm::experiment::family_choices;

class FamilyChoices : public alm::test::TempDirTest {};

// family_choices.csv's reader refuses a damaged record with the file and line, and a run without
// one has no choices.
TEST_F(FamilyChoices, ADamagedRecordIsNamedWithItsLine) {
  EXPECT_TRUE(family_choices::read(path("nothing")).empty());
  FamilyChoice a{1, {{0.25, 0.5}, {0.75, 1}}, {0.5, 2}, {}, 1};
  std::string csv;
  family_choices::append(csv, a);
  a.trial = 2;
  family_choices::append(csv, a);
  EXPECT_EQ(csv, "trial,candidate,chosen,score,u1,u2\n1,1,0,0.5,0.25,0.5\n1,2,1,2,0.75,1\n2,1,0,0.5,0.25,0.5\n2,2,1,2,0.75,1\n");
  std::filesystem::create_directories(path("r"));
  auto error_of = [&](const std::string& text) -> std::string {
    alm::io::write_atomically(path("r/family_choices.csv"), text);
    try {
      family_choices::read(path("r"));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(csv), "");
  EXPECT_EQ(family_choices::read(path("r")).at(2).chosen, 1u);
  const std::string header = csv.substr(0, csv.find('\n') + 1);
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {"trial,score\n", ":1: not the header"},
           {header + "1,1,0,0.5,0.25\n", ":2: not a row of family_choices.csv (5 cells, the header has 6)"},
           {header + "1,1,0,0.5,0.25,1.5\n", ":2: not a row of family_choices.csv (a point's coordinate outside [0, 1])"},
           {header + "1,1,2,0.5,0.25,0.5\n", ":2: not a row of family_choices.csv (trial and candidate must be"},
           {header + "1,1,0,x,0.25,0.5\n", ":2: not a row of family_choices.csv ('x' is not a number)"},
           {header + "1,1,0,0.5,0.25,0.5\n1,3,0,0.5,0.25,0.5\n", ":3: not a row of family_choices.csv (candidate 3 of trial 1 follows candidate 1)"},
           {header + "1,1,1,0.5,0.25,0.5\n1,2,1,0.5,0.25,0.5\n", ":3: not a row of family_choices.csv (a second candidate of trial 1 marked chosen)"},
           {header + "1,1,0,0.5,0.25,0.5\n", ": trial 1 has no candidate marked chosen"}}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("family_choices.csv" + says), std::string::npos) << e;
  }
}

}  // namespace
