// Small 2-D plots drawn with Dear ImGui's draw lists: axes with ticks and labels in data units,
// lines, points, bands. One idea: map data to pixels and draw.
#pragma once

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace alm::viewer {

struct Range {
  double lo = 0, hi = 1;
  /// The range of v's first `count` values (all of them by default), padded.
  static Range of(const std::vector<double>& v, double pad = 0.05, std::size_t count = SIZE_MAX) {
    Range r{INFINITY, -INFINITY};
    for (std::size_t i = 0; i < v.size() && i < count; ++i)
      if (std::isfinite(v[i])) r.lo = std::min(r.lo, v[i]), r.hi = std::max(r.hi, v[i]);
    if (!(r.lo < r.hi)) {
      const double c = std::isfinite(r.lo) ? r.lo : 0.0;
      return {c - 1, c + 1};
    }
    const double p = pad * (r.hi - r.lo);
    return {r.lo - p, r.hi + p};
  }
  void include(double x) {
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
};

class Plot {
 public:
  /// Reserves the rest of the current window's content region (or `height` px, `width` px) for a plot.
  Plot(const char* title, const char* xlabel, const char* ylabel, Range x, Range y, float height = 0, float width = 0) : x_(x), y_(y) {
    ImVec2 avail = ImGui::GetContentRegionAvail();
    if (height > 0) avail.y = std::min(avail.y, height);
    if (width > 0) avail.x = std::min(avail.x, width);
    avail.y = std::max(avail.y, 60.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::Dummy(avail);
    dl_ = ImGui::GetWindowDrawList();
    const float left = 52, bottom = 30, top = 18, right = 8;
    p0_ = ImVec2(origin.x + left, origin.y + top);
    p1_ = ImVec2(origin.x + avail.x - right, origin.y + avail.y - bottom);
    dl_->AddRectFilled(p0_, p1_, IM_COL32(255, 255, 255, 255));
    dl_->AddRect(p0_, p1_, IM_COL32(90, 90, 90, 255));
    // y label at the top of the y axis, the title after it
    dl_->AddText(ImVec2(origin.x + 2, origin.y), IM_COL32(210, 210, 210, 255), ylabel);
    const float title_x = std::max(origin.x + left, origin.x + ImGui::CalcTextSize(ylabel).x + 16);
    dl_->AddText(ImVec2(title_x, origin.y), IM_COL32(235, 235, 235, 255), title);
    dl_->AddText(ImVec2((p0_.x + p1_.x) / 2 - ImGui::CalcTextSize(xlabel).x / 2, p1_.y + 14), IM_COL32(210, 210, 210, 255), xlabel);
    ticks();
    dl_->PushClipRect(p0_, p1_, true);
  }
  ~Plot() { dl_->PopClipRect(); }

  ImVec2 at(double x, double y) const {
    return ImVec2(static_cast<float>(p0_.x + (x - x_.lo) / (x_.hi - x_.lo) * (p1_.x - p0_.x)),
                  static_cast<float>(p1_.y - (y - y_.lo) / (y_.hi - y_.lo) * (p1_.y - p0_.y)));
  }
  void line(const std::vector<double>& xs, const std::vector<double>& ys, ImU32 color, float width = 2) {
    for (std::size_t i = 1; i < xs.size() && i < ys.size(); ++i) {
      if (std::isfinite(ys[i - 1]) && std::isfinite(ys[i])) dl_->AddLine(at(xs[i - 1], ys[i - 1]), at(xs[i], ys[i]), color, width);
    }
  }
  void band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi, ImU32 color) {
    for (std::size_t i = 1; i < xs.size(); ++i) {
      if (!std::isfinite(lo[i - 1]) || !std::isfinite(hi[i - 1]) || !std::isfinite(lo[i]) || !std::isfinite(hi[i])) continue;
      dl_->AddQuadFilled(at(xs[i - 1], lo[i - 1]), at(xs[i], lo[i]), at(xs[i], hi[i]), at(xs[i - 1], hi[i - 1]), color);
    }
  }
  void point(double x, double y, ImU32 color, float radius = 2) {
    if (std::isfinite(x) && std::isfinite(y)) dl_->AddCircleFilled(at(x, y), radius, color, 8);
  }
  void marker(double x, double y, ImU32 color, float size = 7) {
    const ImVec2 c = at(x, y);
    dl_->AddTriangleFilled(ImVec2(c.x, c.y - size), ImVec2(c.x - size, c.y + size), ImVec2(c.x + size, c.y + size), color);
  }
  /// A density view of points (x, y): cells shaded by log(count), as the thesis's Figs. 5.1a, 5.5.
  void density(const std::vector<double>& xs, const std::vector<double>& ys, std::size_t stride_x, int nx = 80, int ny = 50) {
    std::vector<int> count(static_cast<std::size_t>(nx * ny), 0);
    int most = 0;
    for (std::size_t i = 0; i * stride_x < xs.size() && i < ys.size(); ++i) {
      const double x = xs[i * stride_x], y = ys[i];
      const int cx = static_cast<int>((x - x_.lo) / (x_.hi - x_.lo) * nx), cy = static_cast<int>((y - y_.lo) / (y_.hi - y_.lo) * ny);
      if (cx < 0 || cx >= nx || cy < 0 || cy >= ny) continue;
      most = std::max(most, ++count[static_cast<std::size_t>(cy * nx + cx)]);
    }
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) {
        const int c = count[static_cast<std::size_t>(cy * nx + cx)];
        if (!c) continue;
        const double f = std::log(1.0 + c) / std::log(1.0 + most);
        const auto g = static_cast<int>(230 - 210 * f);
        dl_->AddRectFilled(at(x_.lo + (x_.hi - x_.lo) * cx / nx, y_.lo + (y_.hi - y_.lo) * (cy + 1) / ny),
                           at(x_.lo + (x_.hi - x_.lo) * (cx + 1) / nx, y_.lo + (y_.hi - y_.lo) * cy / ny), IM_COL32(g, g, g, 255));
      }
  }
  void hline(double y, ImU32 color) { dl_->AddLine(at(x_.lo, y), at(x_.hi, y), color, 1.5f); }
  void vline(double x, ImU32 color) { dl_->AddLine(at(x, y_.lo), at(x, y_.hi), color, 1.0f); }
  void text(double x, double y, ImU32 color, const char* s) { dl_->AddText(at(x, y), color, s); }
  /// A legend entry in the top-left corner, one per call.
  void legend(const char* name, ImU32 color) {
    const ImVec2 p(p0_.x + 6, p0_.y + 4 + 15 * legend_count_++);
    dl_->AddRectFilled(p, ImVec2(p.x + 12, p.y + 10), color);
    dl_->AddText(ImVec2(p.x + 16, p.y - 2), IM_COL32(30, 30, 30, 255), name);
  }
  ImDrawList* draw_list() { return dl_; }

 private:
  static double nice_step(double span) {
    const double raw = span / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
  }
  void ticks() {
    char buf[32];
    const double sx = nice_step(x_.hi - x_.lo), sy = nice_step(y_.hi - y_.lo);
    for (double t = std::ceil(x_.lo / sx) * sx; t <= x_.hi; t += sx) {
      const ImVec2 p = at(t, y_.lo);
      dl_->AddLine(ImVec2(p.x, p1_.y), ImVec2(p.x, p0_.y), IM_COL32(225, 225, 225, 255));
      std::snprintf(buf, sizeof buf, "%g", std::abs(t) < 1e-12 ? 0.0 : t);
      dl_->AddText(ImVec2(p.x - ImGui::CalcTextSize(buf).x / 2, p1_.y + 1), IM_COL32(200, 200, 200, 255), buf);
    }
    for (double t = std::ceil(y_.lo / sy) * sy; t <= y_.hi; t += sy) {
      const ImVec2 p = at(x_.lo, t);
      dl_->AddLine(ImVec2(p0_.x, p.y), ImVec2(p1_.x, p.y), IM_COL32(225, 225, 225, 255));
      std::snprintf(buf, sizeof buf, "%g", std::abs(t) < 1e-12 ? 0.0 : t);
      dl_->AddText(ImVec2(p0_.x - ImGui::CalcTextSize(buf).x - 3, p.y - 7), IM_COL32(200, 200, 200, 255), buf);
    }
  }

  Range x_, y_;
  ImDrawList* dl_ = nullptr;
  ImVec2 p0_, p1_;
  int legend_count_ = 0;
};

}  // namespace alm::viewer
