from glob import glob

from setuptools import find_packages, setup

package_name = "speech_event"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Pepper listens: voice activity (silero VAD), speech recognition (faster-whisper), muting, "
                "barge-in and sound direction from the four head microphones.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["speech_event = speech_event.speech_event_node:main"]},
)
