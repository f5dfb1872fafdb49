task: door
robot: ur5e
steps: 90000
eval_episodes: 5
eval_mean_return: 741.9363917
eval_std_return: 187.0835528
eval_success_rate: 1
