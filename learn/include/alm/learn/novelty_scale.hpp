// alm/learn/novelty_scale.hpp — a bound that holds on data the learner has not seen yet.
//
// Both learners' bounds are learned from, or fitted to, the samples they saw. On a movement they
// never saw the errors are larger and the bounds do not follow (docs/confidence.md, "On
// movements the learner never saw"). NoveltyScaled wraps any learner and learns, from the stream
// itself, how far the bound falls short on data that is new to the model:
//
//   * every `segment` samples it keeps a copy of the learner that predicts as it does
//     (Learner::copy_for_prediction_into: LWPR leaves out what only learning reads); with
//     segment 0, at the start of every movement (Learner::new_movement) instead, so that every
//     scored sample is one of a movement the copy never practised;
//   * every `every`-th sample after the copy is predicted by the copy, which has not seen it,
//     before the learner learns it, and scored against the copy's bound in the bin b of the
//     copy's novelty u(x) in [0, 1] (Learner::novelty; `bins` bins of equal width in the
//     log-odds log10 u/(1-u) from -4 to 2: most samples have a small novelty, and the bins
//     resolve it);
//   * per output and bin, nu_b is learned by adaptive conformal inference on ln nu (Gibbs &
//     Candès 2021), one online quantile per bin of novelty (a Mondrian taxonomy, Vovk, Gammerman &
//     Shafer 2005, ch. 4.5):
//         ln nu_b <- clip( ln nu_b + eta (1{|y - y_copy| > nu_b sigma_copy} - 0.3173), [0, ln max] )
//   * the bound at a query is the learner's times nu(u(x)), linear between the bins' centres.
//
// nu only widens (nu >= 1): what follows a copy is nearer to it than a new movement is, so the
// samples after a copy say how much wider the bound must be at least; where the learner's own
// bound already covers them (a training movement), nu stays 1 and the bound is the learner's.
// A learner without a novelty measure (Learner::novelty's default, 0 everywhere) gets one bin: a
// single scale for data new to it.
//
// Cost, with the scale on: a copy every `segment` samples, a prediction and a novelty of the copy
// every `every`-th sample, a novelty with every prediction (LWPR: a second pass over the active
// fields; SSGP: a second triangular solve).
//
// Files: save() writes the learner's own file and, beside it, `<path>.novelty` (the scale, the
// parameters and a checksum of the model file it belongs to); load() (learn::load) reads the
// pair. The copy is not saved: a loaded model scores again from its next copy on.
#pragma once

#include "alm/learn/learner.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace alm::learn {

struct NoveltyParams {
  double rate = 0.0;    ///< eta, the step of ln nu per scored sample, in [0, 1]; 0: off (no wrapper)
  int segment = 250;    ///< samples between two copies, >= 0; 0: a copy at each new_movement() only
  int every = 4;        ///< of the samples after a copy, every this-many-th is scored, >= 1
  int bins = 8;         ///< bins of novelty, from 1 to 100, of equal width in log10 u/(1-u) from -4 to 2
  double max = 1000.0;  ///< nu's ceiling, in [1, 1e6]

  /// Throws std::invalid_argument naming the first bad parameter.
  void validate() const;
  /// Sets one parameter by its name (rate, segment, every, bins, max) from text; throws
  /// std::invalid_argument naming it (the range is checked by validate()).
  void set(const std::string& name, const std::string& value);
  static const std::vector<std::string>& names();
};

class NoveltyScaled final : public Learner {
 public:
  /// Wraps `inner` (not null); params validated.
  NoveltyScaled(std::unique_ptr<Learner> inner, const NoveltyParams& params);

  std::string kind() const override { return inner_->kind(); }
  int n_in() const override { return inner_->n_in(); }
  int n_out() const override { return inner_->n_out(); }
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override;
  Prediction predict(const Eigen::VectorXd& x) const override;
  void predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const override;
  void novelty(std::span<const double> x, std::span<double> out) const override { inner_->novelty(x, out); }
  void warm() const override { inner_->warm(); }
  std::vector<int> size() const override { return inner_->size(); }
  int total_size() const override { return inner_->total_size(); }
  std::string size_unit() const override { return inner_->size_unit(); }
  Diagnostics diagnostics() const override { return inner_->diagnostics(); }
  /// The learner's file at `path`, then the scale at `path + ".novelty"` (both crash-safe).
  void save(const std::string& path, const std::string& format = "") const override;
  std::vector<std::pair<std::string, std::string>> formats() const override { return inner_->formats(); }
  std::unique_ptr<Learner> clone() const override;
  /// With segment 0: the copy, taken now (the movement about to start is new to it).
  void new_movement() override;
  /// The learner's: the scale changes the bound, not what a batch would teach.
  std::vector<InformationGain> information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const override {
    return inner_->information_gain(candidates, reference);
  }

  const Learner& inner() const { return *inner_; }
  const NoveltyParams& params() const { return params_; }
  /// nu per output and bin (M x bins), as the bound uses it.
  Eigen::MatrixXd scale() const;
  /// Samples scored against a copy so far, per bin (summed over the outputs).
  const std::vector<std::int64_t>& scored() const { return scored_; }
  /// nu at novelty u for output d (linear between the bins' centres).
  double nu(int d, double u) const;

  /// The scale file's text for the model file whose bytes are `model_bytes`.
  std::string scale_text(const std::string& model_bytes) const;
  /// Wraps `inner` with the scale read from `scale_path`, checked against the model file's bytes.
  /// Throws std::runtime_error naming the file and the line.
  static std::unique_ptr<NoveltyScaled> read(std::unique_ptr<Learner> inner, const std::string& scale_path, const std::string& model_bytes);
  /// The same from the scale file's text; `where` names it in errors.
  static std::unique_ptr<NoveltyScaled> from_text(std::unique_ptr<Learner> inner, const std::string& text, const std::string& where,
                                                  const std::string& model_bytes);

 private:
  NoveltyScaled(const NoveltyScaled& o);

  std::unique_ptr<Learner> inner_;
  NoveltyParams params_;
  Eigen::MatrixXd log_nu_;             ///< (M x bins) ln nu
  std::vector<std::int64_t> scored_;   ///< (bins) samples scored per bin
  std::unique_ptr<Learner> copy_;      ///< the learner as it was at the last copy (null before the first)
  std::int64_t since_copy_ = 0;        ///< samples learned since the last copy (or since the start)
};

/// The scale file beside a model file.
std::string novelty_path(const std::string& model_path);

}  // namespace alm::learn
