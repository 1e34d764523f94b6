#include "config_text.hpp"

#include "toml_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace alm::experiment {

std::string value_text(const Value& v) {
  std::ostringstream o;
  o.precision(17);
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) {
          o << toml::value<std::string>(x);
        } else if constexpr (std::is_same_v<T, bool>) {
          o << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, double>) {
          if (std::isinf(x))
            o << (x > 0 ? "inf" : "-inf");
          else if (std::isnan(x))
            o << "nan";
          else {
            char buf[32];  // the shortest text that reads back as the same double
            const auto r = std::to_chars(buf, buf + sizeof buf, x);
            std::string t(buf, r.ptr);
            if (t.find_first_of(".eE") == std::string::npos) t += ".0";
            o << t;
          }
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          o << x;
        } else if constexpr (std::is_same_v<T, NumberList>) {
          o << "[";
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << value_text(Value(x[i]));
          o << "]";
        } else {
          o << "[";
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << value_text(Value(x[i]));
          o << "]";
        }
      },
      v);
  return o.str();
}

// A TOML node as a Value of the wanted type; empty optional if the type does not fit.
std::optional<Value> convert(const toml::node& n, Type t) {
  switch (t) {
    case Type::integer:
      if (auto v = n.value_exact<std::int64_t>()) return Value(*v);
      return std::nullopt;
    case Type::number:
      if (auto v = n.value_exact<double>()) return Value(*v);
      if (auto v = n.value_exact<std::int64_t>()) return Value(static_cast<double>(*v));
      return std::nullopt;
    case Type::boolean:
      if (auto v = n.value_exact<bool>()) return Value(*v);
      return std::nullopt;
    case Type::text:
      if (auto v = n.value_exact<std::string>()) return Value(*v);
      return std::nullopt;
    case Type::numbers: {
      const auto* a = n.as_array();
      if (!a) return std::nullopt;
      NumberList out;
      for (const auto& e : *a) {
        auto x = convert(e, Type::number);
        if (!x) return std::nullopt;
        out.push_back(std::get<double>(*x));
      }
      return Value(out);
    }
    case Type::gains: {  // one gain for every joint, or one per joint
      if (auto v = convert(n, Type::number)) return Value(NumberList{std::get<double>(*v)});
      return convert(n, Type::numbers);
    }
    case Type::table: {
      const auto* a = n.as_array();
      if (!a) return std::nullopt;
      NumberTable out;
      for (const auto& e : *a) {
        auto row = convert(e, Type::numbers);
        if (!row) return std::nullopt;
        out.push_back(std::get<NumberList>(*row));
      }
      return Value(out);
    }
  }
  return std::nullopt;
}

// An LWPR parameter from TOML: a number, a boolean, a string or an array of numbers, in the
// syntax of alm::lwpr::Params::set.
std::optional<std::string> lwpr_text(const toml::node& n) {
  // numbers in their shortest round-trip form (0.1, not 0.10000000000000001): the text reads back
  // as the same double and as itself
  auto shortest = [](std::string& out, double x) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, x);
    out.append(b, r.ptr);
  };
  if (auto v = n.value_exact<bool>()) return std::string(*v ? "1" : "0");
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  std::string o;
  if (auto v = n.value_exact<double>()) {
    shortest(o, *v);
    return o;
  }
  if (auto v = n.value_exact<std::string>()) return *v;
  if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto x = convert((*a)[i], Type::number);
      if (!x) return std::nullopt;
      if (i) o += ',';
      shortest(o, std::get<double>(*x));
    }
    return o;
  }
  return std::nullopt;
}

}  // namespace alm::experiment
