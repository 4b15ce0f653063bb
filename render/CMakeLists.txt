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

add_library(rockcut_render STATIC
  async_writer.cpp canvas.cpp gl_context.cpp image.cpp movie.cpp overlay.cpp panel.cpp plot.cpp
  renderer.cpp report_figures.cpp scene_sink.cpp snapshot.cpp text.cpp ticks.cpp)
# GL entry points come straight from libOSMesa (GL_GLEXT_PROTOTYPES): Mesa's
# libOSMesa exports the whole core API, so no loader is needed.
target_link_libraries(rockcut_render PUBLIC rockcut_studies
  PRIVATE rockcut_flags PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG Threads::Threads)
# render/ reads a state and study tables and draws them; it never changes a state and
# drives no run.
rockcut_layer(rockcut_render render MAY_INCLUDE kernels engine io analysis studies)
