# Flying a plan: the setpoints a controller takes (full pose, rates, body thrust, rotor
# commands), the frames controllers use (ENU/FLU for ROS, NED/FRD for PX4) and the writers of
# the formats their ecosystems read (docs/flying.md).
omnitraj_layer(flight DEPENDS core state problem io)

# The ROS 1 bag through Debian's librosbag and generated messages, the ROS 2 CDR through
# libfastcdr. rosbag/bag.h includes pluginlib/class_loader.hpp, and Debian's pluginlib-dev is
# the ROS 2 one, in per-package folders (/usr/include/<pkg>/<pkg>/...), with the ROS 2 headers
# it includes: those folders are added for this layer only.
foreach(header rosbag/bag.h trajectory_msgs/MultiDOFJointTrajectory.h nav_msgs/Path.h
               geometry_msgs/PoseStamped.h std_msgs/Header.h ros/time.h fastcdr/Cdr.h)
  string(MAKE_C_IDENTIFIER "OMNITRAJ_HAVE_${header}" var)
  find_path(${var} ${header})
  if(NOT ${var})
    message(FATAL_ERROR "flight/: no ${header} (Debian: librosbag-storage-dev "
                        "libtrajectory-msgs-dev libnav-msgs-dev libfastcdr-dev; "
                        "bash tools/install-deps.sh installs them)")
  endif()
endforeach()
set(omnitraj_flight_include_dirs "")
foreach(pair "pluginlib;pluginlib/class_loader.hpp"
             "class_loader;class_loader/multi_library_class_loader.hpp"
             "rcpputils;rcpputils/shared_library.hpp" "rcutils;rcutils/logging_macros.h"
             "ament_index_cpp;ament_index_cpp/get_resource.hpp")
  list(GET pair 0 package)
  list(GET pair 1 header)
  string(MAKE_C_IDENTIFIER "OMNITRAJ_HAVE_${header}" var)
  find_path(${var} ${header} PATH_SUFFIXES ${package})
  if(NOT ${var})
    message(FATAL_ERROR "flight/: no ${header}, which rosbag/bag.h needs (Debian: pluginlib-dev)")
  endif()
  list(APPEND omnitraj_flight_include_dirs ${${var}})
endforeach()
target_include_directories(omnitraj_flight SYSTEM PRIVATE ${omnitraj_flight_include_dirs})
# One target with the libraries, so that the shared library links them as well.
add_library(omnitraj_flight_deps INTERFACE)
foreach(lib rosbag_storage roscpp_serialization rostime console_bridge fastcdr)
  find_library(OMNITRAJ_LIB_${lib} ${lib})
  if(NOT OMNITRAJ_LIB_${lib})
    message(FATAL_ERROR "flight/: no lib${lib} (Debian: librosbag-storage-dev libfastcdr-dev)")
  endif()
  target_link_libraries(omnitraj_flight_deps INTERFACE ${OMNITRAJ_LIB_${lib}})
endforeach()
target_link_libraries(omnitraj_flight PUBLIC omnitraj_flight_deps)
