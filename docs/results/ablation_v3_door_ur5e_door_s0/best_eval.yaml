task: door
robot: ur5e
steps: 84000
eval_episodes: 5
eval_mean_return: 245.3189955
eval_std_return: 287.0562166
eval_success_rate: 0.4
