# Defaults of the conversation_manager node (ROS 2 params-file format). DEC's values: top_k 5,
# similarity_threshold 0.15, retrieval_mode rag, max_history_turns 15, context_turns 10.
conversation_manager:
  ros__parameters:
    verbose_mode: false
    knowledge_files: ["knowledge/dec_exhibition.json", "tour/dec_environment.yaml"]   # under config/
    index_dir: ""                    # empty: $DEC_RUN_DIR/conversation_index, else ~/.cache/pepper-tour/...
    vector_store: "chroma"           # chroma | numpy
    retrieval_mode: "rag"            # rag | full_context
    top_k: 5
    similarity_threshold: 0.15
    answer_threshold: 0.4
    max_response_sentences: 3
    max_history_turns: 15
    context_turns: 10
    stream_to_tts: false
    language: "english"
    venue: "the Digital Experience Center"
    load_wait: 60.0                  # s a goal waits for the index (built in the background after configure)
    max_prompt_length: 1000
    interfaces_file: ""
    interface_overrides: []
    llm:
      backend: "extractive"          # extractive (offline) | openai (any OpenAI-compatible endpoint)
      base_url: "http://127.0.0.1:8000/v1"
      model: "gpt-4o-mini"
      api_key_env: "OPENAI_API_KEY"
      api_key_file: ""               # the key: $OPENAI_API_KEY (api_key_env), else this file
      timeout: 10.0
      max_duration: 60.0
      temperature: 0.2
      max_tokens: 400
      json_mode: false
      system_prompt: ""
