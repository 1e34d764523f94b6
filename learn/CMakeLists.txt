# alm::learn — the Learner interface the layers above the learners use, and its adapters.
add_library(alm_learn src/lwpr_learner.cpp src/learner.cpp)
add_library(alm::learn ALIAS alm_learn)
target_include_directories(alm_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(alm_learn PUBLIC alm::lwpr PRIVATE alm_warnings)
