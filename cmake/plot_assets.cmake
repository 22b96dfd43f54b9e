# The browser code lever's HTML pages carry inline: uPlot (npm, web/package.json, installed by
# scripts/setup.sh) and the page's own script and style (apps/lever/plot_page.*), compiled into
# the library lever_plot_assets as string_views (apps/lever/plot_assets.hpp).
set(LEVER_UPLOT_DIST ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/uplot/dist)
if(NOT EXISTS ${LEVER_UPLOT_DIST}/uPlot.iife.min.js)
  message(FATAL_ERROR "uPlot is missing (${LEVER_UPLOT_DIST}): run scripts/setup.sh, or `npm ci --prefix web`")
endif()
set(LEVER_PLOT_ASSET_FILES
  uplot_js=${LEVER_UPLOT_DIST}/uPlot.iife.min.js
  uplot_css=${LEVER_UPLOT_DIST}/uPlot.min.css
  page_js=${CMAKE_CURRENT_SOURCE_DIR}/apps/lever/plot_page.js
  page_css=${CMAKE_CURRENT_SOURCE_DIR}/apps/lever/plot_page.css)
set(LEVER_PLOT_ASSET_DEPENDS)
foreach(entry IN LISTS LEVER_PLOT_ASSET_FILES)
  string(REGEX REPLACE "^[^=]*=" "" path "${entry}")
  list(APPEND LEVER_PLOT_ASSET_DEPENDS ${path})
endforeach()
string(REPLACE ";" "|" LEVER_PLOT_ASSET_ARG "${LEVER_PLOT_ASSET_FILES}")
set(LEVER_PLOT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/plot_assets.cpp)
add_custom_command(OUTPUT ${LEVER_PLOT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LEVER_PLOT_ASSETS_CPP} -DHEADER=apps/lever/plot_assets.hpp
          -DNAMESPACE=lever::cli -DFILES=${LEVER_PLOT_ASSET_ARG} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${LEVER_PLOT_ASSET_DEPENDS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding uPlot and the plot page's script" VERBATIM)
add_library(lever_plot_assets STATIC ${LEVER_PLOT_ASSETS_CPP})
target_include_directories(lever_plot_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
