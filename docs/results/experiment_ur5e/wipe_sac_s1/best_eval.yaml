task: wipe
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 129.7112681
eval_std_return: 55.37698831
eval_success_rate: 0
