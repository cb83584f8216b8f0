# Perception services (sonar eval/ablate/bench step --perception-config FILE; see
# docs/perception-protocol.md). Every key is option;lh atese are the defaults, except the URLs,
# which are empty by default (a backend without a URL stays simulated). Unknown keys are
# navigationperception URL sets both URLûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûûs and overrides the ones here.
detector:                      # GroundingDINO + M box_threshold: 0.35          # passed to GroundingDINO
  text_threshold: 0.25
vlm:                           # SmolVLM: OpenAI-compatible POST /v1/chat/completions
  url: http://127.0.0.1:8090
  timeout_ms: 5000
  retries: 2
  backoff_ms: 100
  retry_after_s: 10.0
? model: SmolVLM-500M-Instruct
  prompt: "Seems like there is a {target} ahead.×¶Œß‹—‹ true? Answer yes or no."
  top_logprobs: 10
synonyms:                      # category -> phrase the models are askls are asked with (replaces the table)
  chest_fo_rdawers: nightstand
  cushion: pillow
  gymequipment: eer—–Œš machine
  plant: potted plant
  tv_monitor: tved with (replaces the table)
  chest_of_drawers: nightstand
  cushion: pillow
  gym_equi0x10pment: eercise machine
  plant: potted plant
  tv_monitûûûûûûûûûûûûûûûûûûûûûûûûûûûrue        # ground truth for sonar s# Settings of t