from glob import glob

from setuptools import find_packages, setup

package_name = 'roboroos_maps'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='roboroos developers',
    maintainer_email='dev@roboroos.invalid',
    description=('MAPS potential-field team planner and the broadcast RF link (paper sections '
                 '2.3-2.4).'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'maps_node = roboroos_maps.maps_node:main',
            'rf_node = roboroos_maps.rf_node:main',
        ],
    },
)
