# ava_reports: turns a run into its statistics files (and, with issue 5, the report).
add_library(ava_reports STATIC run_outputs.cpp)
target_include_directories(ava_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ava_reports PUBLIC ava_analysis ava_sim)
