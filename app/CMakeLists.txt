add_executable(ava main.cpp)
target_link_libraries(ava PRIVATE ava_viz ava_sim)
