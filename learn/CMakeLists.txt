# alm::learn — the Learner interface the layers above the learners use, and its adapters.
add_library(alm_learn src/lwpr_learner.cpp src/learner.cpp)
add_library(alm::learn ALIAS alm_learn)
alm_export(alm_learn learn)
target_link_libraries(alm_learn PUBLIC alm::lwpr PRIVATE $<BUILD_INTERFACE:alm_warnings>)
