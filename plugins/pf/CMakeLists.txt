wisp_add_plugin(pf SOURCES pf_estimator.cpp pf_options.cpp particles.cpp accessibility.cpp
                motion_model.cpp ap_beliefs.cpp learned_aps.cpp rank_likelihood.cpp
                rss_gradient.cpp)
