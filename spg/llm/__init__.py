"""Optional LLM backends (OpenAI-compatible chat completions): Sketch, Generalize, the GPT-4 baseline.

Never needed: the offline parser and the symbolic synthesiser are the defaults. Model output is
data: parsed and validated by spg.lang, executed only by our interpreter, verified by execution.
"""

from spg.llm.client import ChatClient, LLMConfig, LLMError

__all__ = ["ChatClient", "LLMConfig", "LLMError"]
