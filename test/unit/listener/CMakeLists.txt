# The listener's EL kinds on hand-made world-model replicas (listener_test_<topic>).
actionpool_test_folder(listener LIBS actionpool::listener_service)
