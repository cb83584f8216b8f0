# SONAR against real models (docs/real-models.md): SmolVLM-500M served by llama-server on port
# 8080 and a GroundingDINO + Mobile-SAM service speaking docs/perception-protocol.md on 8081.
detector:
  url: http://127.0.0.1:8081
  timeout_ms: 3000
  retries: 1
  box_threshold: 0.35
  text_threshold: 0.25
vlm:
  url: http://127.0.0.1:8080
  timeout_ms: 3000
  retries: 1
  model: SmolVLM-500M-Instruct
  prompt: "Seems like there is a {target} ahead. Is that true? Answer yes or no."
  top_logprobs: 10
simulation_fields: false      # real models see only the image
