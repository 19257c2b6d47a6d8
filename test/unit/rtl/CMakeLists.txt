actionpool_test_folder(rtl LIBS actionpool::rtl)
