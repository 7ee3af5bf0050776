"""Reading and writing LiDAR data (KITTI / SemanticKITTI first; more loaders follow)."""
