# alm::experiment — configurations, the trial loop of each task, metrics, the run directory.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a run's files (manifest.cpp)
add_library(alm_experiment src/config.cpp src/config_text.cpp src/config_checks.cpp src/keys.cpp src/key_names.cpp src/params.cpp src/session.cpp src/particle_task.cpp src/arm_task.cpp src/run.cpp src/manifest.cpp src/sweep.cpp src/sweep_scores.cpp src/sweep_compact.cpp src/toml_text.cpp src/step_log.cpp src/local_pool.cpp src/slurm.cpp src/process.cpp src/resolve.cpp src/learner_defaults.cpp src/stability.cpp src/steps_csv.cpp src/recorders.cpp src/make_plant.cpp src/family.cpp src/family_choices.cpp src/tracking.cpp src/curricula/curricula.cpp src/curricula/fixed.cpp src/curricula/random.cpp src/curricula/cover.cpp src/curricula/max_uncertainty.cpp src/curricula/info_gain.cpp src/curricula/learning_progress.cpp)
add_library(alm::experiment ALIAS alm_experiment)
alm_export(alm_experiment experiment)
target_link_libraries(alm_experiment
  PUBLIC alm::learn alm::explore alm::sim alm::control nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus OpenSSL::Crypto ZLIB::ZLIB $<BUILD_INTERFACE:alm_io> $<BUILD_INTERFACE:alm_warnings>)
