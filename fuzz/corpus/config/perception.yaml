# Perception services (sonar eval/ablate/bench step --perception-config FILE; see
# docs/perception-protocol.md). Every key is optional; these are the defaults, except the URLs,
# which are empty by default (a backend without a URL stays simulated). Unknown keys are
# errors. --perception URL sets both URLs and overrides the ones here.
detector:                      # GroundingDINO + Mobile-SAM: POST /detect, POST /segment
  url: http://127.0.0.1:8090
  timeout_ms: 5000             # bound on connecting and on each read and write of a request
  retries: 2                   # extra attempts after a failed one (0..5)
  backoff_ms: 100              # wait before retry k: backoff_ms * 2^(k-1)
  retry_after_s: 10.0          # after a call failed every attempt, skip the service this long
  box_threshold: 0.35          # passed to GroundingDINO
  text_threshold: 0.25
vlm:                           # SmolVLM: OpenAI-compatible POST /v1/chat/completions
  url: http://127.0.0.1:8090
  timeout_ms: 5000
  retries: 2
  backoff_ms: 100
  retry_after_s: 10.0
  model: SmolVLM-500M-Instruct
  prompt: "Seems like there is a {target} ahead. Is that true? Answer yes or no."
  top_logprobs: 10
synonyms:                      # category -> phrase the models are asked with (replaces the table)
  chest_of_drawers: nightstand
  cushion: pillow
  gym_equipment: exercise machine
  plant: potted plant
  tv_monitor: tv
simulation_fields: true        # ground truth for sonar serve-perception; false for real models
jpeg_quality: 90
