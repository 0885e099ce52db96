# The labelling tool's logic: label files, import, proposals, order, requests, the HTTP server.
target_sources(vqgrasp_labelling PRIVATE image_import.cpp label_api.cpp label_order.cpp
                                     label_server.cpp label_store.cpp proposals.cpp
                                     save_request.cpp)
