"""The conversation_manager node in-process: a goal answered by a streaming fake LLM publishes each sentence
on text_to_speech/input before the result arrives; the services; bad goals are refused with a reason."""
import time

from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from std_msgs.msg import String
from std_srvs.srv import Trigger

from conversation_manager.conversation_manager_node import ConversationManagerNode
from conversation_manager.fake_llm import Behaviour, FakeLLMServer, json_reply
from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.action import ConversationManager
from dec_interfaces.srv import SetLanguage

ANSWER = ("The drone carries blood to rural clinics. It flies about one hundred kilometres on one charge. "
          "A health worker orders it with a text message.")


def test_goal_streams_sentences_to_tts_before_the_result(tmp_path):
    with FakeLLMServer(Behaviour(reply=json_reply(ANSWER, "ASK_EXHIBIT_QUESTION", 0.8), tokens_per_s=20.0)) as llm, \
            RosHarness() as harness:
        params = [Parameter("index_dir", value=str(tmp_path / "index")), Parameter("llm.backend", value="openai"),
                  Parameter("llm.base_url", value=llm.base_url), Parameter("llm.timeout", value=5.0)]
        node = harness.add_node(ConversationManagerNode(context=harness.context, parameter_overrides=params))
        probe = harness.make_node("conversation_probe")
        heard = []
        probe.create_subscription(String, "/text_to_speech/input",
                                  lambda m: heard.append((time.monotonic(), m.data)), 10)
        t0 = time.monotonic()
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        t_configure = time.monotonic() - t0
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        client = DecActionClient(probe, ConversationManager, "/conversation_manager")
        assert wait_for(lambda: node.tts_pub.get_subscription_count() > 0, 10.0)

        call = ActionCall(client, ConversationManager.Goal(prompt="How far can the drone fly?",
                                                           stream=ConversationManager.Goal.STREAM_ON),
                          server_timeout=10.0, result_timeout=30.0)
        assert call.wait() is CallState.SUCCEEDED      # sent at once: it waited for the index loading
        t_result = time.monotonic()
        assert node.ready.is_set() and not node.load_error
        print(f"configure took {t_configure:.2f} s; the index was ready {node.core.last_load['seconds']} s later")
        r = call.result
        assert r.success and r.response == ANSWER and r.intent == "ASK_EXHIBIT_QUESTION"
        assert abs(r.confidence - 0.8) < 1e-6 and "Drone delivery model" in r.sources
        assert r.message == "answered by the language model"
        assert wait_for(lambda: len(heard) == 3, 5.0)
        assert " ".join(text for _, text in heard) == ANSWER
        assert heard[0][0] < t_result and heard[1][0] < t_result      # spoken while the answer was generated
        assert call.feedback is not None and call.feedback.status == "generating"

        # the mission's goal (no stream field): the stream_to_tts parameter (off) decides; the LLM failing
        # falls back to the knowledge base and says so
        llm.behaviour = Behaviour(mode="http_error", status=500)
        call = ActionCall(client, ConversationManager.Goal(prompt="How far can the drone fly?"),
                          server_timeout=10.0, result_timeout=30.0)
        assert call.wait() is CallState.SUCCEEDED and call.result.success
        assert "one hundred kilometres" in call.result.response and "HTTP 500" in call.result.message
        time.sleep(0.3)
        assert len(heard) == 3

        bad = ActionCall(client, ConversationManager.Goal(prompt="   "), server_timeout=10.0)
        assert bad.wait() is CallState.FAILED and "empty prompt" in bad.error

        def service(srv_type, name, request):
            c = ServiceCall(probe.create_client(srv_type, name), request, server_timeout=10.0,
                            response_timeout=10.0)
            assert c.wait() is CallState.SUCCEEDED, c.error
            return c.response

        assert service(Trigger, "/conversation_manager/clear_history", Trigger.Request()).message == \
            "cleared 2 turn(s) of history"
        reloaded = service(Trigger, "/conversation_manager/reload_knowledge", Trigger.Request())
        assert reloaded.success and "index unchanged" in reloaded.message
        assert service(SetLanguage, "/conversation_manager/set_language", SetLanguage.Request(language="sw")).success
        node.trigger_deactivate()
        node.trigger_cleanup()


def test_missing_knowledge_file_fails_configure(tmp_path):
    with RosHarness() as harness:
        node = harness.add_node(ConversationManagerNode(context=harness.context, parameter_overrides=[
            Parameter("index_dir", value=str(tmp_path)), Parameter("knowledge_files", value=["nope.json"])]))
        assert node.trigger_configure() == TransitionCallbackReturn.FAILURE
