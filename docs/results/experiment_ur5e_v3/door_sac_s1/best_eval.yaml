task: door
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 580.8044669
eval_std_return: 404.001623
eval_success_rate: 1
