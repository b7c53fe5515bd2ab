# The MPI communicator behind RankGroup: the only code that includes mpi.h. What links it
# sees ISOPART_WITH_MPI and may run `isopart index/query --shards` across mpirun's ranks.
add_library(isopart_mpi STATIC mpi_rank_group.cpp)
target_include_directories(isopart_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_mpi PUBLIC isopart_query PRIVATE MPI::MPI_CXX isopart_warnings)
target_compile_definitions(isopart_mpi INTERFACE ISOPART_WITH_MPI=1)
target_link_libraries(isopart_cli_libs INTERFACE isopart_mpi)
