# The Dynamixel Protocol 1.0 driver (no Qt, no ODE) and the servo-bus simulator on a pty.
add_library(skygraph_dynamixel
  dynamixel/packet.cpp
  dynamixel/status_error.cpp
  dynamixel/control_table.cpp
  dynamixel/serial_port.cpp
  dynamixel/serial_baud_linux.cpp
  dynamixel/joint_limits.cpp
  dynamixel/torque_guard.cpp
  dynamixel/bus.cpp
)
target_link_libraries(skygraph_dynamixel PUBLIC Threads::Threads)

add_library(skygraph_busim
  busim/pty.cpp
  busim/first_order_backend.cpp
  busim/bus_simulator.cpp
  busim/sim_options.cpp
)
target_link_libraries(skygraph_busim PUBLIC skygraph_dynamixel)

add_executable(skygraph-busim busim/main.cpp)
target_link_libraries(skygraph-busim PRIVATE skygraph_busim)

# The ODE King Spider as the simulator's backend: the simulator program links sims (see
# busim/spider_backend.h); the driver library itself stays free of them.
add_library(skygraph_busim_spider busim/spider_backend.cpp)
target_link_libraries(skygraph_busim_spider PUBLIC skygraph_busim skygraph_sims Eigen3::Eigen)
target_link_libraries(skygraph-busim PRIVATE skygraph_busim_spider)
