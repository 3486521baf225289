from setuptools import find_packages, setup

package_name = "face_detection"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", ["config/face_detection_configuration.yaml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Faces, head pose and mutual gaze in the camera image, tracked (mediapipe or SixDRepNet360).",
    license="Apache-2.0",
    entry_points={"console_scripts": ["face_detection = face_detection.face_detection_node:main"]},
)
