# Pool-service tests; they share the world-model tests' private PostgreSQL cluster.
if(TARGET actionpool::pool)
  actionpool_test_folder(pool LIBS actionpool::pool actionpool::demo PG)
endif()
