# The C example over an installed bubblecast:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/it/is/installed && cmake --build build
# builds cast_and_bend (the shared library), cast_and_bend_static (the static one) and
# hang_curve (a hanging muscle through the experiment layer, exp_rod.h).
cmake_minimum_required(VERSION 3.21)
project(bubblecast_example LANGUAGES C)

find_package(bubblecast 0.1 REQUIRED COMPONENTS static)

add_executable(cast_and_bend cast_and_bend.c)
target_link_libraries(cast_and_bend PRIVATE bubblecast::bubblecast)

add_executable(cast_and_bend_static cast_and_bend.c)
target_link_libraries(cast_and_bend_static PRIVATE bubblecast::static)

add_executable(hang_curve hang_curve.c)
target_link_libraries(hang_curve PRIVATE bubblecast::bubblecast m)
