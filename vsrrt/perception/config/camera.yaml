# Segmentation parameters for recorded clouds in a camera's optical frame (x right, y down, z
# forward), e.g. the mOSD scenes and PCL's table_scene_mug_stereo_textured.pcd. Without a gravity
# estimate the plane is not constrained to a direction: the dominant plane is the table, its normal
# turned towards the sensor. With one, set constrain_normal: true and expected_normal to "up" in the
# camera frame (a camera tilted down by a has up = [0, -cos a, -sin a]).
# `vsrrt segment --cloud F.pcd` uses these when no --config is given.
preset: camera
crop: {enabled: false}
plane: {constrain_normal: false, expected_normal: [0, -1, 0], max_normal_angle_deg: 60}
self_filter: {enabled: false}
