#include "alm/experiment/steps_csv.hpp"

#include <alm/io/csv_row.hpp>
#include <alm/io/excerpt.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <stdexcept>
#include <string_view>

namespace alm::experiment {

namespace {

constexpr std::size_t kLeading = 3;   // step, trial, time
constexpr std::size_t kTrailing = 4;  // trusted, mode, setpoint, rfs
constexpr std::size_t kGroups = 9;

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// The record's vectors in steps.csv's order.
template <class R>
auto groups(R& r) {
  return std::array{&r.q, &r.qd, &r.qdd_desired, &r.qdd_observed, &r.tau, &r.tau_predicted, &r.conf, &r.tau_before, &r.tau_true};
}

}  // namespace

namespace steps_csv {

const std::vector<const char*>& vector_columns() {
  static const std::vector<const char*> names = {"q", "qd", "qdd_desired", "qdd_observed", "tau", "tau_predicted", "conf", "tau_before", "tau_true"};
  return names;
}

std::string header(int dof) {
  std::string h = "step,trial,time";
  for (const char* name : vector_columns())
    for (int i = 0; i < dof; ++i) h += std::string(",") + name + std::to_string(i);
  h += ",trusted,mode,setpoint,rfs\n";
  return h;
}

void append_row(const StepRecord& r, std::string& out) {
  out += std::to_string(r.step);
  out += ',';
  out += std::to_string(r.trial);
  out += ',';
  put(out, r.time);
  for (const Eigen::VectorXd* v : groups(r))
    for (Eigen::Index i = 0; i < v->size(); ++i) {
      out += ',';
      put(out, (*v)[i]);
    }
  out += r.trusted ? ",1," : ",0,";
  out += r.mode;
  out += ',';
  out += std::to_string(r.setpoint);
  out += ',';
  out += std::to_string(r.rfs);
  out += '\n';
}

}  // namespace steps_csv

namespace {

// Why a header is not this ALM's, precisely: the columns it lacks and those it has that this ALM
// does not write, for the number of joints its q columns give.
std::string header_difference(const std::vector<std::string>& have) {
  int dof = 0;
  for (const auto& c : have)
    if (c.size() > 1 && c[0] == 'q' && std::all_of(c.begin() + 1, c.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) ++dof;
  if (dof == 0) return "not the header of a steps.csv (no q0 column; it starts '" + io::excerpt(have.empty() ? std::string() : have.front()) + "')";
  std::vector<std::string_view> cells;
  const std::string want_text = steps_csv::header(dof);
  io::split_row(std::string_view(want_text).substr(0, want_text.size() - 1), cells);
  const std::vector<std::string> want(cells.begin(), cells.end());
  auto list = [](const std::vector<std::string>& of, const std::vector<std::string>& without) {
    std::string out;
    for (const auto& c : of)
      if (std::find(without.begin(), without.end(), c) == without.end()) out += (out.empty() ? "" : ", ") + c;
    return out;
  };
  const std::string missing = list(want, have), extra = list(have, want);
  std::string why = "not the columns of a steps.csv this ALM writes for " + std::to_string(dof) + " joint(s)";
  if (!missing.empty()) why += ": it lacks " + missing;
  if (!extra.empty()) why += std::string(missing.empty() ? ": it has " : "; it has ") + extra + ", which this ALM does not write";
  if (missing.empty() && extra.empty()) why += ": the same columns in another order";
  return why + " (a run made by an older ALM: alm run RUN_DIR/config.toml makes it again with this one)";
}

}  // namespace

StepsReader::StepsReader(std::string path) : path_(std::move(path)), in_(path_) {
  if (!in_) throw std::runtime_error(path_ + ": cannot open");
  if (!std::getline(in_, text_)) throw std::runtime_error(path_ + ": empty (no header)");
  std::vector<std::string_view> cells;
  io::split_row(text_, cells);
  columns_.assign(cells.begin(), cells.end());
  const std::size_t cols = columns_.size();
  if (cols < kLeading + kGroups + kTrailing || (cols - kLeading - kTrailing) % kGroups != 0 || steps_csv::header(static_cast<int>((cols - kLeading - kTrailing) / kGroups)) != text_ + "\n")
    throw std::runtime_error(path_ + ":1: " + header_difference(columns_));
  dof_ = static_cast<int>((cols - kLeading - kTrailing) / kGroups);
}

bool StepsReader::next(StepRecord& rec) {
  if (!std::getline(in_, text_)) {
    if (in_.bad()) throw std::runtime_error(path_ + ": read failed after line " + std::to_string(line_));
    return false;
  }
  ++line_;
  auto where = [&] { return path_ + ":" + std::to_string(line_); };
  std::vector<std::string_view>& c = cells_;
  io::split_row(text_, c);
  if (c.size() != columns_.size())
    throw std::runtime_error(where() + ": " + std::to_string(c.size()) + " cells, the header has " + std::to_string(columns_.size()) + " (a truncated file?)");
  std::size_t k = 0;
  auto bad = [&](const char* what) {
    return std::runtime_error(where() + ": column " + columns_[k] + ": '" + std::string(c[k].substr(0, 40)) + "' is not " + what);
  };
  auto parse = [&](auto v, const char* what) {
    const auto r = std::from_chars(c[k].data(), c[k].data() + c[k].size(), v);
    if (c[k].empty() || r.ec != std::errc() || r.ptr != c[k].data() + c[k].size()) throw bad(what);
    ++k;
    return v;
  };
  auto number = [&] { return parse(0.0, "a number"); };
  auto integer = [&] { return parse(0L, "an integer"); };
  rec.step = integer();
  rec.trial = static_cast<int>(integer());
  rec.time = number();
  for (Eigen::VectorXd* v : groups(rec)) {
    v->resize(dof_);
    for (int i = 0; i < dof_; ++i) (*v)[i] = number();
  }
  if (c[k] != "0" && c[k] != "1") throw bad("0 or 1");
  rec.trusted = c[k++] == "1";
  rec.mode = nullptr;
  for (auto m : {explore::Mode::initial, explore::Mode::controlled, explore::Mode::exploring})
    if (c[k] == explore::mode_name(m)) rec.mode = explore::mode_name(m);
  if (!rec.mode) throw bad("a mode (initial, controlled or exploring)");
  ++k;
  rec.setpoint = static_cast<int>(integer());
  rec.rfs = static_cast<int>(integer());
  rec.high_gain = false;
  rec.model = nullptr;
  rec.plant = nullptr;
  return true;
}

}  // namespace alm::experiment
