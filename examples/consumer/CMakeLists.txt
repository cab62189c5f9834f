# A program outside the freeboard tree that finds an installed freeboard with find_package.
# -DFB_CONSUMER_STATIC=ON links the static library (freeboard::freeboard_static) instead.
cmake_minimum_required(VERSION 3.16)
project(freeboard_consumer C)
option(FB_CONSUMER_STATIC "Link freeboard::freeboard_static instead of the shared library" OFF)
find_package(freeboard 0.1 REQUIRED)
add_executable(consumer main.c)
if(FB_CONSUMER_STATIC)
  target_link_libraries(consumer PRIVATE freeboard::freeboard_static)
else()
  target_link_libraries(consumer PRIVATE freeboard::freeboard)
endif()
