task: door
robot: ur5e
steps: 58000
eval_episodes: 5
eval_mean_return: 325.349303
eval_std_return: 273.9943036
eval_success_rate: 0.2
