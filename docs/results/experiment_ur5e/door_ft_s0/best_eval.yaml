task: door
robot: ur5e
steps: 48000
eval_episodes: 5
eval_mean_return: 261.581388
eval_std_return: 224.9206179
eval_success_rate: 0.2
