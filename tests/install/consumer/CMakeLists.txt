# A downstream project: find_package(flexid) after `cmake --install`, link the three libraries.
cmake_minimum_required(VERSION 3.25)
project(flexid_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(flexid REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE flexid::ancf flexid::identify flexid::tracker)
