actionpool_test_folder(sim LIBS actionpool::sim)
