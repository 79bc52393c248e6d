# GA server: optimisers, SQLite store, lease scheduler, coordinator, network
# layer and the strider-server executable.
foreach(dir opt store sched campaign)
  add_subdirectory(${dir})
endforeach()

# Coordinator (runs, leases, verification) and network layer (Asio
# acceptor, sessions): everything of the server but main().
add_library(strider_server
  coordinator/run_coordinator.cpp coordinator/coordinator.cpp coordinator/spot_check_draw.cpp coordinator/client_trust.cpp
  coordinator/verification_vote.cpp coordinator/plan_retry.cpp
  net/listen_address.cpp net/session.cpp net/server.cpp)
target_link_libraries(strider_server PUBLIC strider_core strider_protocol strider_opt strider_sched strider_store strider_campaign
                      Boost::boost Threads::Threads)

add_subdirectory(http)  # the dashboard (--http)

add_executable(strider-server server_main.cpp)
target_link_libraries(strider-server PRIVATE strider_server strider_http strider_flags)
install(TARGETS strider-server RUNTIME DESTINATION bin)
