task: door
robot: ur5e
steps: 94000
eval_episodes: 5
eval_mean_return: 251.9707884
eval_std_return: 111.0801495
eval_success_rate: 0
