# rockcut_render: offscreen crack maps, panels, movies and plots (OSMesa, libpng, FreeType).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

set(ROCKCUT_FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
if(NOT EXISTS ${ROCKCUT_FONT})
  message(FATAL_ERROR "rockcut_render needs the font ${ROCKCUT_FONT}: install the Debian "
                      "package fonts-dejavu-core, or configure with -DROCKCUT_RENDER=OFF")
endif()

file(GLOB ROCKCUT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockcut_render STATIC ${ROCKCUT_RENDER_SOURCES})
target_include_directories(rockcut_render PUBLIC ${PROJECT_SOURCE_DIR})
# GL entry points come straight from libOSMesa (GL_GLEXT_PROTOTYPES): Mesa's
# libOSMesa exports the whole core API, so no loader is needed.
target_link_libraries(rockcut_render PUBLIC rockcut_core
  PRIVATE rockcut_flags PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG Threads::Threads)
