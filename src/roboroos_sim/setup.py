from glob import glob

from setuptools import find_packages, setup

package_name = 'roboroos_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['scenarios/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='roboroos developers',
    maintainer_email='dev@roboroos.invalid',
    description=('pymunk simulator of the RoboRoos field: world, motors, encoders, '
                 'overhead camera, referee and opponents.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'sim_node = roboroos_sim.sim_node:main',
            'camera_node = roboroos_sim.camera_node:main',
            'referee_node = roboroos_sim.referee_node:main',
            'opponents_node = roboroos_sim.opponents_node:main',
        ],
    },
)
