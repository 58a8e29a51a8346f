"""Files in and out: trajectory format, rosbag2 bags, DCC exports, previews, plots, summaries."""
