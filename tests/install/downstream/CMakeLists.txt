# A downstream project as a user would write it: it knows DropD only through the installed
# package (find_package + DropD::dropd), never through this source tree.
cmake_minimum_required(VERSION 3.22)
project(dropd_downstream LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(DropD 0.1 REQUIRED)

add_executable(track_synthetic track_synthetic.cc)
target_compile_options(track_synthetic PRIVATE -Wall -Wextra -Werror)
target_link_libraries(track_synthetic PRIVATE DropD::dropd)
