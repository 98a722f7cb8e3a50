# ovallab_render: OpenGL 3.3 core renderer of frames and report figures (OSMesa or GLFW context);
# PDF and SVG figures through cairo (its FreeType face of the embedded font; libxml2 puts the SVG's
# text in as <text>)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo cairo-pdf cairo-svg cairo-ft freetype2)  # libcairo2-dev (GLOBAL: tests/render sees cairo_canvas.h)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)  # libxml2-dev

# the ui font is compiled into the library, so binaries do not depend on the working directory
find_file(OVALLAB_FONT_TTF DejaVuSans.ttf
  PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/TTF /usr/share/fonts/dejavu
  DOC "DejaVu Sans TTF embedded into ovallab_render (Debian: fonts-dejavu-core)" REQUIRED)
set(OVALLAB_FONT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/dejavu_sans_ttf.cpp)
add_custom_command(
  OUTPUT ${OVALLAB_FONT_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${OVALLAB_FONT_TTF} -DOUTPUT=${OVALLAB_FONT_CPP}
          -DSYMBOL=k_dejavu_sans_ttf -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${OVALLAB_FONT_TTF} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding DejaVuSans.ttf"
  VERBATIM)

add_library(ovallab_render
  src/cairo_canvas.cpp
  src/canvas.cpp
  src/colour.cpp
  src/colormap_tables.cpp
  src/figure_files.cpp
  src/figures.cpp
  src/font.cpp
  src/gl_functions.cpp
  src/gl_program.cpp
  src/layout.cpp
  src/osmesa_context.cpp
  src/periodic.cpp
  src/plot.cpp
  src/png.cpp
  src/renderer.cpp
  src/rose.cpp
  src/scene_layers.cpp
  src/shaders.cpp
  src/svg_text.cpp
  ${OVALLAB_FONT_CPP})
add_library(ovallab::render ALIAS ovallab_render)
target_include_directories(ovallab_render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(ovallab_render PUBLIC cxx_std_20)
target_link_libraries(ovallab_render PRIVATE PkgConfig::OSMESA PkgConfig::STB PkgConfig::CAIRO PkgConfig::LIBXML2
                      ovallab_options)

# example and benchmark: 8192 ovals, ~12000 chains, plots at 1920x1080 (not installed)
add_executable(render_demo demo/render_demo.cpp)
target_link_libraries(render_demo PRIVATE ovallab_render ovallab_engine ovallab_options)  # the engine builds its ovals
