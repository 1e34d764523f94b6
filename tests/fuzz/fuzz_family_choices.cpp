// libFuzzer target: family_choices.csv's reader (the replay's and alm.load_run's). A file is read
// or refused with std::runtime_error naming it; a file that is read, written again by the run's
// writer, reads back to the same choices.
#include <alm/experiment/family_choices.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace {

bool same(const alm::experiment::FamilyChoice& a, const alm::experiment::FamilyChoice& b) {
  if (a.trial != b.trial || a.chosen != b.chosen || a.points != b.points || a.scores.size() != b.scores.size()) return false;
  for (std::size_t k = 0; k < a.scores.size(); ++k)
    if (!(a.scores[k] == b.scores[k] || (std::isnan(a.scores[k]) && std::isnan(b.scores[k])))) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  namespace fc = alm::experiment::family_choices;
  try {
    const auto read = fc::parse(text, "/fuzz/family_choices.csv");
    std::string again;
    for (const auto& [trial, choice] : read) fc::append(again, choice);
    if (read.empty()) return 0;
    const auto back = fc::parse(again, "/fuzz/again.csv");
    if (back.size() != read.size()) std::abort();
    for (const auto& [trial, choice] : read)
      if (!same(back.at(trial), choice)) std::abort();
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("/fuzz/family_choices.csv:", 0) != 0) std::abort();  // names the file (and the line)
  }
  return 0;
}
