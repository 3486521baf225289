from glob import glob

from setuptools import find_packages, setup

package_name = "text_to_speech"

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
    description="Speech synthesis for Pepper: espeak-ng, Kokoro-82M, ElevenLabs or NAOqi, played locally or on "
                "the robot.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["text_to_speech = text_to_speech.text_to_speech_node:main"]},
)
