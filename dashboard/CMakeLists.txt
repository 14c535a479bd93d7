# SPDX-License-Identifier: Apache-2.0
# hk_dashboard: hk-monitor's live dashboard. live_robot (what the page shows of a robot, as JSON
# frames; plain C++) and the server (websocketpp over standalone Asio: the page's files and the
# live WebSocket stream). web/: the page (its libraries from npm: deploy/install-deps.sh).
add_library(hk_dashboard STATIC
  src/live_robot.cpp
  src/listen_address.cpp
  src/dashboard_command.cpp
  src/dashboard_server.cpp)
target_include_directories(hk_dashboard PUBLIC include)
target_link_libraries(hk_dashboard PUBLIC hk_common nlohmann_json::nlohmann_json PRIVATE
  Threads::Threads)
target_compile_definitions(hk_dashboard PUBLIC
  HK_DASHBOARD_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")
install(FILES web/index.html web/dashboard.js web/dashboard.css
        DESTINATION share/homeokinesis-dds/dashboard)
install(FILES web/node_modules/uplot/dist/uPlot.iife.min.js web/node_modules/uplot/dist/uPlot.min.css
        DESTINATION share/homeokinesis-dds/dashboard/node_modules/uplot/dist OPTIONAL)
