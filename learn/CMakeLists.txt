# alm::learn — the Learner interface the layers above the learners use, and its adapters.
add_library(alm_learn src/lwpr_learner.cpp src/ssgp_learner.cpp src/learner.cpp src/async_learner.cpp src/novelty_scale.cpp)
find_package(Threads REQUIRED)
add_library(alm::learn ALIAS alm_learn)
alm_export(alm_learn learn)
target_link_libraries(alm_learn PUBLIC alm::lwpr alm::ssgp Threads::Threads PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:alm_io> $<BUILD_INTERFACE:alm_warnings>)
