# The one static library every tool links. Heavy headers (CGAL, OpenCV,
# tinygltf, PROJ, GDAL, libtiff) are included only by files under adapters/.
file(GLOB_RECURSE GF_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gestalt_forest STATIC ${GF_LIB_SOURCES})
target_include_directories(gestalt_forest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gestalt_forest PRIVATE
  GF_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  GF_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/share/gestalt-forest/configs")
target_link_libraries(gestalt_forest
  PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11 TBB::tbb
  PRIVATE ${GeographicLib_LIBRARIES} CGAL::CGAL opencv_core opencv_imgproc opencv_imgcodecs opencv_ml opencv_dnn
          OpenImageIO::OpenImageIO embree OpenMeshCore OpenMeshTools meshoptimizer::meshoptimizer
          PROJ::proj GDAL::GDAL TIFF::TIFF)
target_include_directories(gestalt_forest PRIVATE ${OpenCV_INCLUDE_DIRS} ${GeographicLib_INCLUDE_DIRS})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION share/gestalt-forest/configs)
