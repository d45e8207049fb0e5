# The debug drawings (src/draw: OpenCV on the core's results, no ROS), shared by sht_track's video
# and the nodelet's ~debug images. sht_draw_library(SUFFIX CORE): one copy per core build, as
# sht_tools_library makes, so that a target never mixes a native and a portable core. It reads
# a stage's header (the superpixel colours): the core's private headers, SHT_CORE_PRIVATE_INCLUDE.
function(sht_draw_library suffix core)
  add_library(sht_draw${suffix} STATIC src/draw/overlay.cpp)
  target_include_directories(sht_draw${suffix} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/draw)
  target_include_directories(sht_draw${suffix} PRIVATE ${SHT_CORE_PRIVATE_INCLUDE})
  target_link_libraries(sht_draw${suffix} PUBLIC ${core} ${OpenCV_LIBS})
  set_target_properties(sht_draw${suffix} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
