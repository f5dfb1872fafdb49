task: door
robot: ur5e
steps: 84000
eval_episodes: 5
eval_mean_return: 241.4188748
eval_std_return: 159.3240525
eval_success_rate: 0
