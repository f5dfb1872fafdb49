task: door
robot: ur5e
steps: 84000
eval_episodes: 5
eval_mean_return: 345.1829404
eval_std_return: 55.65776244
eval_success_rate: 0.4
