task: door
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 954.3832779
eval_std_return: 2.039069371
eval_success_rate: 1
