task: door
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 736.5929375
eval_std_return: 362.6096311
eval_success_rate: 0.8
