task: door
robot: ur5e
steps: 72000
eval_episodes: 5
eval_mean_return: 535.2853356
eval_std_return: 350.8864962
eval_success_rate: 0.6
