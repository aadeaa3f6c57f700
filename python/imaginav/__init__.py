"""imaginav's Python side: the rosbag writer behind `imaginav-navigate --bag`."""
