# rig::db — the SQLite store (README.md here). Depends on rig::common only. Public
# headers under include/rig/db/, sources under src/.
file(GLOB RIG_DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_db ${RIG_DB_SOURCES})
add_library(rig::db ALIAS rig_db)
target_include_directories(rig_db PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# SQLiteCpp is PUBLIC: database.hpp hands out SQLite::Database& for advanced use.
target_link_libraries(rig_db PUBLIC rig::common SQLiteCpp Threads::Threads
                             PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)
