// alm/experiment/manifest.hpp — a finished run is verifiable: manifest.json lists every file the
// run wrote with its size and SHA-256 (FIPS 180-4), written last and atomically.
//
//   {"format": "alm-run-manifest", "version": 1, "algorithm": "sha256",
//    "files": {"config.toml": {"bytes": 2313, "sha256": "9f86d0..."}, ...}}
//
// A run writes it after summary.json and before it removes INCOMPLETE, so a run that shows no
// INCOMPLETE and a summary.json has one unless it was made before manifests existed (ALM 0.9 and
// earlier). Listed are the run's own records (config.toml, steps.csv or the digests a sweep keeps instead, trials.csv,
// summary.json, model.EXT, slurm.json, family_*.csv); not the viewer's saved models and
// screenshots, which come and go after the run, nor a figures/ directory.
#pragma once

#include <string>
#include <vector>

namespace alm::experiment {

/// The manifest's file name in a run directory.
inline constexpr const char* kManifest = "manifest.json";

/// SHA-256 of a file's bytes as 64 lowercase hex digits; throws std::runtime_error naming the
/// file if it cannot be read.
std::string sha256_file(const std::string& path);

/// Writes run_dir/manifest.json (atomically) for the run's records as they are now, less the
/// files named in `leave_out` (about to be removed).
void write_manifest(const std::string& run_dir, const std::vector<std::string>& leave_out = {});

/// What verifying a run found.
struct RunCheck {
  enum State { verified, no_manifest, damaged } state = no_manifest;
  /// For a damaged run: each file that does not match, "summary.json: 20 bytes where the
  /// manifest says 5130", "steps.csv: missing", "summary.json: changed (its SHA-256 is not the
  /// manifest's)", or the manifest's own fault.
  std::vector<std::string> problems;
  /// The problems joined: "DIR: summary.json: ...; steps.csv: missing".
  std::string what(const std::string& run_dir) const;
};

/// Checks every file the manifest lists (sizes first, then checksums).
RunCheck check_run(const std::string& run_dir);

/// Moves a damaged run's directory aside, never deleting anything: to damaged_root/NAME, NAME
/// being `name` or, where that is taken, name-2, name-3, ... Returns the new path.
std::string move_aside(const std::string& run_dir, const std::string& damaged_root, const std::string& name);

}  // namespace alm::experiment
