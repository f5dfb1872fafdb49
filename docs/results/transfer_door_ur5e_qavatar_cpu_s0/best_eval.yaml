task: door
robot: ur5e
steps: 68000
eval_episodes: 5
eval_mean_return: 961.1747516
eval_std_return: 3.55415538
eval_success_rate: 1
