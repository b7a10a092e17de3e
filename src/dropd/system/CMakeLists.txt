# Layer 'system': run configuration loading, the assembly of perception + front end + back end for
# one camera (TrackingPipeline), and the public library facade dropd::System (docs/api.md). Sits
# above eval / sim and below app, which builds its commands on it.
dropd_add_layer(system
  SOURCES
    camera_source.cc
    perception_config.cc
    run_config.cc
    slam_config.cc
    system.cc
    tracking_pipeline.cc
  DEPS
    dropd::eval
    dropd::sim
    dropd::slam
    dropd::frontend
    dropd::perception
    dropd::io
    dropd::core
    nlohmann_json::nlohmann_json)
