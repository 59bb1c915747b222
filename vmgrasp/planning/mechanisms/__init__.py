"""One virtual mechanism per grasp type; the grasp registry (vmgrasp.grasps) names each."""
