// The reference LWPR library's XML model format (doc/lwpr_xml.dtd): models trained with its C,
// C++, Matlab or Python front ends load here, and ALM's models load there. ALM writes numbers
// with 17 significant digits (the reference writes 6), so its own files round-trip exactly.
#include "fields.hpp"

#include <alm/io/excerpt.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <limits>
#include <map>

namespace alm::lwpr::detail {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void put(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %.17g", v);
  out += buf;
}

struct XmlWriter {
  std::string& out;
  int level;
  void indent() { out.append(static_cast<std::size_t>(level), '\t'); }
  void integer(const char* name, std::int64_t& v) {
    indent();
    out += "<integer name='" + std::string(name) + "'> " + std::to_string(v) + " </integer>\n";
  }
  void flag(const char* name, bool& v) {
    std::int64_t i = v ? 1 : 0;
    integer(name, i);
  }
  void scalar(const char* name, double& v) {
    indent();
    out += "<scalar name='" + std::string(name) + "'>";
    put(out, v);
    out += " </scalar>\n";
  }
  void vector(const char* name, Eigen::VectorXd& v, int len) {
    indent();
    out += "<vector name='" + std::string(name) + "' length='" + std::to_string(len) + "'>\n";
    for (int i = 0; i < len; ++i) {
      indent();
      put(out, v[i]);
      out += '\n';
    }
    indent();
    out += "</vector>\n";
  }
  void matrix(const char* name, Eigen::MatrixXd& m, int rows, int cols) {
    indent();
    out += "<matrix name='" + std::string(name) + "' rows='" + std::to_string(rows) + "' columns='" + std::to_string(cols) + "'>\n";
    for (int i = 0; i < rows; ++i) {
      indent();
      for (int j = 0; j < cols; ++j) put(out, m(i, j));
      out += '\n';
    }
    indent();
    out += "</matrix>\n";
  }
};

// Reads the named children of one element (<LWPR>, <SubModel> or <ReceptiveField>).
class XmlReader {
 public:
  XmlReader(const pugi::xml_node& parent, std::string where, const std::string& text) : where_(std::move(where)), text_(text) {
    for (pugi::xml_node c : parent.children()) {
      if (c.type() != pugi::node_element) continue;
      const char* name = c.attribute("name").value();
      if (*name) children_[std::string(c.name()) + ":" + name] = c;
    }
  }

  [[noreturn]] void fail(const pugi::xml_node& at, const std::string& why) const {
    throw Error(where_ + (at ? ":" + std::to_string(line_of(at)) : std::string()) + ": " + why);
  }

  void integer(const char* name, std::int64_t& v) {
    auto node = find("integer", name);
    auto values = numbers(node, name);
    if (values.size() != 1) fail(node, std::string("<integer name='") + name + "'> must hold one value");
    // in range before the conversion: converting NaN or 1e30 to an integer is undefined
    constexpr double kLimit = 9223372036854775808.0;  // 2^63
    if (!(values[0] >= -kLimit && values[0] < kLimit)) fail(node, std::string("'") + name + "' is not a 64-bit integer");
    v = static_cast<std::int64_t>(values[0]);
    if (static_cast<double>(v) != values[0]) fail(node, std::string("'") + name + "' is not an integer");
  }
  void flag(const char* name, bool& v) {
    std::int64_t i = 0;
    integer(name, i);
    v = i != 0;
  }
  void scalar(const char* name, double& v) {
    auto node = find("scalar", name);
    auto values = numbers(node, name);
    if (values.size() != 1) fail(node, std::string("<scalar name='") + name + "'> must hold one value");
    v = values[0];
  }
  void vector(const char* name, Eigen::VectorXd& v, int len) {
    auto node = find("vector", name);
    const int declared = node.attribute("length").as_int(-1);
    if (declared != len) {
      fail(node, std::string("vector '") + name + "' is declared with length " + std::to_string(declared) + ", expected " + std::to_string(len));
    }
    auto values = numbers(node, name);
    if (static_cast<int>(values.size()) != len) {
      fail(node, std::string("vector '") + name + "' holds " + std::to_string(values.size()) + " values, expected " + std::to_string(len));
    }
    v = Eigen::Map<Eigen::VectorXd>(values.data(), len);
  }
  void matrix(const char* name, Eigen::MatrixXd& m, int rows, int cols) {
    auto node = find("matrix", name);
    const int r = node.attribute("rows").as_int(-1), c = node.attribute("columns").as_int(-1);
    if (r != rows || c != cols) {
      fail(node, std::string("matrix '") + name + "' is declared " + std::to_string(r) + "x" + std::to_string(c) + ", expected " +
                     std::to_string(rows) + "x" + std::to_string(cols));
    }
    auto values = numbers(node, name);
    if (static_cast<int>(values.size()) != rows * cols) {
      fail(node, std::string("matrix '") + name + "' holds " + std::to_string(values.size()) + " values, expected " + std::to_string(rows * cols));
    }
    m.resize(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = values[static_cast<std::size_t>(i * cols + j)];  // row by row
  }

  int line_of(const pugi::xml_node& n) const {
    const auto off = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, n.offset_debug()));
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(std::min(off, text_.size())), '\n'));
  }

 private:
  pugi::xml_node find(const char* tag, const char* name) const {
    auto it = children_.find(std::string(tag) + ":" + name);
    if (it == children_.end()) throw Error(where_ + ": missing <" + tag + " name='" + name + "'>");
    return it->second;
  }

  std::vector<double> numbers(const pugi::xml_node& node, const char* name) const {
    std::vector<double> out;
    const std::string s = node.child_value();
    const char* p = s.c_str();
    const char* end = p + s.size();
    while (true) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p >= end) break;
      double v = 0;
      auto r = std::from_chars(p, end, v);
      if (r.ec != std::errc()) {
        fail(node, std::string("'") + name + "': cannot read a number at '" +
                       io::excerpt(std::string_view(p, static_cast<std::size_t>(end - p)), 20) + "'");
      }
      out.push_back(v);
      p = r.ptr;
    }
    return out;
  }

  std::string where_;
  const std::string& text_;
  std::map<std::string, pugi::xml_node> children_;
};

}  // namespace

}  // namespace alm::lwpr::detail

namespace alm::lwpr {

using namespace detail;

void Model::save_xml(const std::string& path) const {
  State& m = *s_;  // visitors take references; the writer only reads
  if (m.predicts_only) throw Error("lwpr: cannot write a copy made for prediction only (copy_for_prediction)");
  if (m.params.linear_residual)
    throw Error("lwpr: cannot write " + path + " in the reference's XML format: with linear_residual the fields hold the linear prior's residual, which that format cannot carry (save it in ALM's format)");
  const int n = m.params.n_in;
  std::string out = "<?xml version='1.0' encoding='US-ASCII' ?>\n<LWPR";
  if (!m.name.empty()) out += " name='" + xml_escape(m.name) + "'";
  out += " nIn='" + std::to_string(n) + "' nOut='" + std::to_string(m.params.n_out) + "' kernel='" +
         (m.params.kernel == Kernel::gaussian ? "Gaussian" : "BiSquare") + "'>\n";
  XmlWriter top{out, 1};
  visit_model_fields(m, top);
  for (std::size_t d = 0; d < m.outputs.size(); ++d) {
    Output& o = m.outputs[d];
    out += "\t<SubModel out_dim='" + std::to_string(d) + "' numRFS='" + std::to_string(o.fields.size()) + "'>\n";
    std::int64_t pruned = o.n_pruned;
    XmlWriter{out, 2}.integer("n_pruned", pruned);
    for (Field& f : o.fields) {
      out += "\t\t<ReceptiveField nReg='" + std::to_string(f.n_reg) + "'>\n";
      XmlWriter rf{out, 3};
      double act = last_activation(f, m.n_data);
      visit_field_fields(f, n, act, rf);
      out += "\t\t</ReceptiveField>\n";
    }
    out += "\t</SubModel>\n";
  }
  out += "</LWPR>\n";
  write_atomically(path, out);
}

Model Model::load_xml(const std::string& path) { return load_xml_text(read_file(path), path); }

Model Model::load_xml_text(const std::string& text, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    const auto off = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, parsed.offset));
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min(off, text.size())), '\n'));
    throw Error(path + ":" + std::to_string(line) + ": not well-formed XML (" + parsed.description() + ")");
  }
  pugi::xml_node root = doc.child("LWPR");
  if (!root) throw Error(path + ": no <LWPR> root element (not an LWPR XML model)");
  const int n_in = root.attribute("nIn").as_int(0);
  const int n_out = root.attribute("nOut").as_int(0);
  if (n_in < 1 || n_out < 1 || n_in > Params::kMaxDimension || n_out > Params::kMaxDimension) {
    throw Error(path + ": <LWPR> needs positive nIn and nOut attributes");
  }
  check_declared_size(path, text.size(), n_in, n_out);
  Params p(n_in, n_out);
  const std::string kern = root.attribute("kernel").value();
  if (kern.empty() || kern == "Gaussian")
    p.kernel = Kernel::gaussian;
  else if (kern == "BiSquare" || kern == "Bisquare")
    p.kernel = Kernel::bisquare;
  else
    throw Error(path + ": unknown kernel '" + kern + "'");

  auto st = std::make_unique<State>(p);
  st->name = root.attribute("name").value();
  XmlReader top(root, path, text);
  visit_model_fields(*st, top);

  std::vector<bool> seen(static_cast<std::size_t>(n_out), false);
  for (pugi::xml_node sub : root.children("SubModel")) {
    const int d = sub.attribute("out_dim").as_int(-1);
    if (d < 0 || d >= n_out || seen[static_cast<std::size_t>(d)]) {
      top.fail(sub, "<SubModel> has a missing, out-of-range or repeated out_dim");
    }
    seen[static_cast<std::size_t>(d)] = true;
    Output& o = st->outputs[static_cast<std::size_t>(d)];
    std::int64_t pruned = 0;
    XmlReader(sub, path, text).integer("n_pruned", pruned);
    if (pruned < 0 || pruned > std::numeric_limits<int>::max()) top.fail(sub, "'n_pruned' is out of range");
    o.n_pruned = static_cast<int>(pruned);
    int k = 0;
    for (pugi::xml_node rf : sub.children("ReceptiveField")) {
      const int R = rf.attribute("nReg").as_int(0);
      if (R < 1 || R > n_in) {
        top.fail(
            rf, "<ReceptiveField> " + std::to_string(k) + " of output " + std::to_string(d) + " has nReg " + std::to_string(R) + " outside [1, nIn]");
      }
      Field f = blank_field(n_in, R);
      visit_field_fields(f, n_in, f.w, XmlReader(rf, path + " (output " + std::to_string(d) + ", field " + std::to_string(k) + ")", text));
      o.fields.push_back(std::move(f));
      ++k;
    }
    const int declared = sub.attribute("numRFS").as_int(k);
    if (declared != k) {
      top.fail(sub, "<SubModel out_dim='" + std::to_string(d) + "'> declares " + std::to_string(declared) + " fields but holds " + std::to_string(k));
    }
  }
  estimate_calibration(*st);
  finish_load(*st, path);
  Model model(st->params);
  model.s_ = std::move(st);
  return model;
}

}  // namespace alm::lwpr
