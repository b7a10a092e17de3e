# Layer 'sim': synthetic sequences (renderer, scenes, camera motions, TUM-layout writer) and the
# simulated depth / ground-truth segmentation sources. Depends on the perception interfaces only
# (depth_estimator.h, instance_segmenter.h are header-only).
dropd_add_layer(sim
  SOURCES
    camera_motion.cc
    capsule_mesh.cc
    depth_error_model.cc
    depth_error_presets.cc
    furniture_builder.cc
    ground_truth_segmenter.cc
    handheld_motion.cc
    lighting.cc
    lighting_baker.cc
    loop_motion.cc
    mover_builder.cc
    mover_scenarios.cc
    moving_object.cc
    people_builder.cc
    photo_decor.cc
    photo_library.cc
    photo_scenarios.cc
    polygon_projector.cc
    polygon_rasterizer.cc
    quad_face.cc
    renderer.cc
    room_builder.cc
    rotation_motion.cc
    scenario.cc
    scene.cc
    seeding.cc
    sensor_noise.cc
    sequence_generator.cc
    sequence_writer.cc
    simulated_depth_estimator.cc
    structured_depth_error.cc
    sine_mix.cc
    surface_style.cc
    texture.cc
    texture_painter.cc
    trajectory_motion.cc
    walk_motion.cc
    walk_path.cc
    walking_person.cc
  DEPS
    dropd::io
    opencv_imgproc
    opencv_imgcodecs)
if(TARGET dropd_perception)
  target_link_libraries(dropd_sim PUBLIC dropd::perception)
endif()
