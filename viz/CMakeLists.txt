# ava_viz: the OSMesa field-of-view renderer and the contrast pass (issue 3);
# VTK for the scene's triangles. OSMesa is loaded at run time (osmesa_gl.cpp),
# so nothing here links a GL library.
# Debian's VTK config needs MPI::MPI_C defined first (README, machine facts).
find_package(MPI COMPONENTS C QUIET)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms FiltersCore
             FiltersGeneral FiltersSources IOGeometry IOPLY)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
add_library(ava_viz STATIC osmesa_gl.cpp scene_mesh.cpp snapshot.cpp contrast.cpp osmesa_fov.cpp png.cpp)
target_include_directories(ava_viz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ava_viz PUBLIC ava_sim PRIVATE ${VTK_LIBRARIES} glm::glm OpenImageIO::OpenImageIO ${CMAKE_DL_LIBS})
# The contrast pass runs over every pixel of each snapshot: let the compiler vectorise it.
set_source_files_properties(contrast.cpp PROPERTIES COMPILE_OPTIONS "-O3")
